// TickWorker: the closed loop's one background thread for sensing and planning.

#include "scenarios/tick_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace hapsim::scenarios {
namespace {

TEST(TickWorker, RunsEachPostedJobOnOneOtherThread) {
  TickWorker w;
  std::thread::id first, id;
  int sum = 0;
  for (int i = 1; i <= 100; ++i) {
    w.post([&, i] {
      id = std::this_thread::get_id();
      sum += i;
    });
    EXPECT_TRUE(w.posted());
    w.wait();
    EXPECT_FALSE(w.posted());
    if (i == 1) first = id;
    EXPECT_EQ(id, first);  // the same thread every time, not one per job
  }
  EXPECT_NE(first, std::this_thread::get_id());
  EXPECT_EQ(sum, 5050);
}

TEST(TickWorker, WaitRethrowsWhatTheJobThrewAndTheWorkerGoesOn) {
  TickWorker w;
  w.post([] { throw std::runtime_error("sensing failed"); });
  EXPECT_THROW(
      {
        try {
          w.wait();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "sensing failed");
          throw;
        }
      },
      std::runtime_error);
  bool ran = false;
  w.post([&] { ran = true; });
  EXPECT_NO_THROW(w.wait());  // the error was collected once, not again
  EXPECT_TRUE(ran);
  EXPECT_NO_THROW(w.wait());  // nothing posted: returns at once
}

TEST(TickWorker, PostingTwiceWithoutWaitingIsRefused) {
  TickWorker w;
  w.post([] {});
  EXPECT_THROW(w.post([] {}), std::logic_error);
  w.wait();
}

TEST(TickWorker, DestroyingItWaitsForTheJobInFlight) {
  // a loop that ends by an error leaves its last job posted; the worker must finish it before the
  // state the job uses goes (declared before the worker, destroyed after it)
  std::atomic<bool> release{false}, done{false};
  std::thread releaser;
  {
    TickWorker w;
    w.post([&] {
      while (!release.load()) std::this_thread::yield();
      done = true;
    });
    releaser = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      release = true;
    });
  }
  EXPECT_TRUE(done.load());
  releaser.join();
}

}  // namespace
}  // namespace hapsim::scenarios
