#pragma once
// One long-lived background thread that runs the closed loop's sensing and planning, one job at
// a time, while the caller's thread steps physics.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace hapsim::scenarios {

/// Runs one job at a time on its own thread: post() hands over a job, wait() blocks until it is
/// done and rethrows what it threw. The thread lives as long as the worker, so a loop that posts a
/// job every planner tick does not start a thread each time (a thread that is woken, unlike one
/// that is started, gets a core back at once from lower-priority work such as frames).
/// Destroying the worker waits for a posted job to finish, so the job may use anything declared
/// before the worker.
class TickWorker {
 public:
  TickWorker();
  ~TickWorker();
  TickWorker(const TickWorker&) = delete;
  TickWorker& operator=(const TickWorker&) = delete;

  /// Starts `job` on the worker's thread. Must not be called while a job is posted and not yet
  /// waited for (std::logic_error).
  void post(std::function<void()> job);
  /// True between post() and the wait() that collects the job.
  bool posted() const { return posted_; }
  /// Blocks until the posted job is done; rethrows the exception it ended with. Returns at once
  /// when nothing is posted.
  void wait();

 private:
  void loop();
  bool posted_ = false;  // the caller's view, changed by post() and wait() only
  std::mutex mu_;
  std::condition_variable cv_;
  std::function<void()> job_;  // under mu_: the job to run, empty once it ran
  bool running_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once the fields above exist
};

}  // namespace hapsim::scenarios
