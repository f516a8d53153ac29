#pragma once
// The file system assimp reads through when hapsim loads a mesh. It passes every call on to
// assimp's own, and counts: a reader that keeps reading at the end of its file, or reads the file
// over and over, is stopped with an exception, which assimp turns into a failed import. assimp
// 5.2's PLY reader, for one, asks for the next value of a list once per count the file declares,
// whatever is left of the file: a face claiming 10^9 indices made 10^9 empty reads (minutes).
// The checks before assimp (scene_check.h) refuse the known shapes of such a file; this bound
// holds for the ones they do not foresee.

#include <assimp/DefaultIOSystem.h>

#include <cstddef>
#include <string>
#include <utility>

namespace hapsim::engine {

/// A reader may ask for data at the end of a file this many times in one import.
inline constexpr long kMaxEndOfFileReads = 64;
/// A reader may read this many times a file's size (plus kReadSlackBytes) from it.
inline constexpr long kMaxReadsPerByte = 64;
inline constexpr size_t kReadSlackBytes = size_t{1} << 20;

class BoundedIOSystem : public Assimp::DefaultIOSystem {
 public:
  /// `main_file`: the file the import is of; the message names any other file the reader opens
  explicit BoundedIOSystem(std::string main_file) : main_file_(std::move(main_file)) {}
  Assimp::IOStream* Open(const char* file, const char* mode) override;
  void Close(Assimp::IOStream* stream) override;

  /// Empty while every read kept within the bounds; else what the reader did, for the message.
  const std::string& overrun() const { return overrun_; }

 private:
  friend class BoundedStream;
  std::string main_file_;
  std::string overrun_;
};

}  // namespace hapsim::engine
