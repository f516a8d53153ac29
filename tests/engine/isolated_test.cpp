// runIsolated: the child's answer, its errors and its limits come back as one line each.

#include "engine/isolated.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/input_error.h"

namespace {

using hapsim::engine::IsolationFailure;
using hapsim::engine::IsolationLimits;
using hapsim::engine::runIsolated;
using Kind = IsolationFailure::Kind;

// the failure `work` ends in (an empty message and kError when it returned)
IsolationFailure failureOf(const std::function<std::string()>& work,
                           const IsolationLimits& limits = {}) {
  try {
    runIsolated(work, limits);
  } catch (const IsolationFailure& e) {
    return e;
  }
  return IsolationFailure(Kind::kError, "");
}

TEST(Isolated, ReturnsTheBytesTheWorkReturnedAndLeavesTheCallerAsItWas) {
  int touched = 0;
  std::string big(1 << 20, 'x');
  big[12345] = '\0';
  const std::string back = runIsolated(
      [&] {
        touched = 1;  // the child's copy
        return big;
      },
      {});
  EXPECT_EQ(back, big);
  EXPECT_EQ(touched, 0);
}

TEST(Isolated, ErrorsComeBackWithTheirMessages) {
  const IsolationFailure input =
      failureOf([]() -> std::string { throw hapsim::InputError("a.obj: bad face"); });
  EXPECT_EQ(input.kind, Kind::kInputError);
  EXPECT_STREQ(input.what(), "a.obj: bad face");
  const IsolationFailure other =
      failureOf([]() -> std::string { throw std::runtime_error("something else"); });
  EXPECT_EQ(other.kind, Kind::kError);
  EXPECT_STREQ(other.what(), "something else");
}

TEST(Isolated, ACrashIsAnAnswerNotTheCallersEnd) {
  const IsolationFailure crash = failureOf([]() -> std::string {
    std::raise(SIGTERM);
    return "never";
  });
  EXPECT_EQ(crash.kind, Kind::kCrash);
  EXPECT_STREQ(crash.what(), "crashed (SIGTERM)");
  const IsolationFailure quiet = failureOf([]() -> std::string { _exit(0); });
  EXPECT_EQ(quiet.kind, Kind::kCrash);
}

TEST(Isolated, WorkThatRunsPastItsCpuTimeIsStopped) {
  IsolationLimits limits;
  limits.cpu_s = 1;
  const IsolationFailure e = failureOf(
      []() -> std::string {
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;
      },
      limits);
  EXPECT_EQ(e.kind, Kind::kCpu);
  EXPECT_STREQ(e.what(), "ran past its limit of 1 s of CPU time");
}

TEST(Isolated, WorkThatAllocatesPastItsMemoryIsStopped) {
  if (!hapsim::engine::kMemoryLimitHolds)
    GTEST_SKIP() << "AddressSanitizer maps terabytes up front: the address space is not limited";
  IsolationLimits limits;
  limits.memory_mb = 64;
  const IsolationFailure e = failureOf(
      [] {
        std::vector<std::string> grow;
        for (int i = 0; i < 64; ++i) grow.emplace_back(size_t{16} << 20, 'x');  // 1 GB in all
        return std::string("all of it");
      },
      limits);
  EXPECT_EQ(e.kind, Kind::kMemory);
  EXPECT_STREQ(e.what(), "needed more than its limit of 64 MB");
}

}  // namespace
