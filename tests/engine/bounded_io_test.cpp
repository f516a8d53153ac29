// BoundedIOSystem: a reader that keeps asking for data at the end of its file is stopped.

#include "engine/bounded_io.h"

#include <gtest/gtest.h>

#include <assimp/IOStream.hpp>

#include <stdexcept>

#include "tests/engine/terrain_test_util.h"

namespace {

using hapsim::engine::BoundedIOSystem;
using hapsim::engine::kMaxEndOfFileReads;

// a scratch file holding `text`, open for reading through a BoundedIOSystem of its own
struct Opened {
  Opened(const std::string& name, const std::string& text)
      : path(hapsim::test::writeScratch(name, text)), io(path), f(io.Open(path.c_str(), "rb")) {}
  ~Opened() {
    if (f) io.Close(f);
  }
  std::string path;
  BoundedIOSystem io;
  Assimp::IOStream* f;
};

TEST(BoundedIO, ReadsAtTheEndOfTheFileAreCountedAndStopped) {
  Opened file("bounded.txt", "twelve bytes");
  BoundedIOSystem& io = file.io;
  Assimp::IOStream* f = file.f;
  ASSERT_NE(f, nullptr);
  char buf[16];
  EXPECT_EQ(f->Read(buf, 1, sizeof buf), 12u);  // a short read is not at the end yet
  for (long i = 0; i < kMaxEndOfFileReads; ++i) ASSERT_EQ(f->Read(buf, 1, 1), 0u);
  EXPECT_TRUE(io.overrun().empty());
  EXPECT_THROW(f->Read(buf, 1, 1), std::runtime_error);
  EXPECT_EQ(io.overrun(), "the reader asked for data past the end of the file 65 times");
  // once stopped, every further call stops too: a reader that swallows one exception cannot go on
  EXPECT_THROW(f->Seek(0, aiOrigin_SET), std::runtime_error);
  EXPECT_THROW(f->Read(buf, 1, 1), std::runtime_error);
}

TEST(BoundedIO, AFileReadOverAndOverIsStopped) {
  Opened file("bounded_again.txt", "abc");
  BoundedIOSystem& io = file.io;
  Assimp::IOStream* f = file.f;
  ASSERT_NE(f, nullptr);
  char buf[4];
  EXPECT_THROW(
      for (;;) {
        f->Seek(0, aiOrigin_SET);
        f->Read(buf, 1, 3);
      },
      std::runtime_error);
  EXPECT_NE(io.overrun().find("over 64 times its size"), std::string::npos) << io.overrun();
}

}  // namespace
