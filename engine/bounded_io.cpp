#include "engine/bounded_io.h"

#include <assimp/IOStream.hpp>

#include <memory>
#include <stdexcept>

namespace hapsim::engine {

// Counts what flows through one open file. Once a bound is crossed every further call throws
// too, so a reader that catches the first exception still cannot go on.
class BoundedStream : public Assimp::IOStream {
 public:
  BoundedStream(BoundedIOSystem& owner, Assimp::IOStream* inner, std::string name)
      : owner_(owner), inner_(inner), name_(std::move(name)) {
    const size_t size = inner->FileSize();
    max_bytes_ = size * kMaxReadsPerByte + kReadSlackBytes;
  }
  ~BoundedStream() override { owner_.DefaultIOSystem::Close(inner_); }

  size_t Read(void* buffer, size_t size, size_t count) override {
    stopIfOverrun();
    const size_t items = inner_->Read(buffer, size, count);
    bytes_ += items * size;
    if (items == 0 && size * count > 0) ++end_reads_;
    if (end_reads_ > kMaxEndOfFileReads)
      overrun("asked for data past the end of the file " + std::to_string(end_reads_) + " times");
    else if (bytes_ > max_bytes_)
      overrun("read " + std::to_string(bytes_) + " bytes of it, over " +
              std::to_string(kMaxReadsPerByte) + " times its size");
    return items;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    stopIfOverrun();
    return inner_->Seek(offset, origin);
  }
  size_t Tell() const override { return inner_->Tell(); }
  size_t FileSize() const override { return inner_->FileSize(); }
  void Flush() override {}

 private:
  void stopIfOverrun() const {
    if (!owner_.overrun_.empty()) throw std::runtime_error(owner_.overrun_);
  }
  [[noreturn]] void overrun(const std::string& what) {
    const bool other = name_ != owner_.main_file_;
    owner_.overrun_ = "the reader " + what + (other ? " (reading '" + name_ + "')" : "");
    throw std::runtime_error(owner_.overrun_);
  }

  BoundedIOSystem& owner_;
  Assimp::IOStream* inner_;
  std::string name_;
  size_t max_bytes_ = 0;
  size_t bytes_ = 0;
  long end_reads_ = 0;
};

Assimp::IOStream* BoundedIOSystem::Open(const char* file, const char* mode) {
  const std::string m = mode ? mode : "";
  Assimp::IOStream* inner = DefaultIOSystem::Open(file, mode);
  // only reads are bounded; assimp writes nothing when it imports
  if (!inner || m.find('r') == std::string::npos) return inner;
  return new BoundedStream(*this, inner, file);
}

void BoundedIOSystem::Close(Assimp::IOStream* stream) {
  if (auto* bounded = dynamic_cast<BoundedStream*>(stream)) {
    delete bounded;
    return;
  }
  DefaultIOSystem::Close(stream);
}

}  // namespace hapsim::engine
