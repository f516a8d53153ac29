#include "scenarios/tick_worker.h"

#include <stdexcept>
#include <utility>

#include "engine/fp_env.h"

namespace hapsim::scenarios {

TickWorker::TickWorker() : thread_([this] { loop(); }) {}

TickWorker::~TickWorker() {
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return !job_ && !running_; });
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void TickWorker::post(std::function<void()> job) {
  if (posted_) throw std::logic_error("TickWorker::post: the last job was not waited for");
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = std::move(job);
    error_ = nullptr;
  }
  posted_ = true;
  cv_.notify_all();
}

void TickWorker::wait() {
  if (!posted_) return;
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return !job_ && !running_; });
    error = std::exchange(error_, nullptr);
  }
  posted_ = false;
  if (error) std::rethrow_exception(error);
}

void TickWorker::loop() {
  engine::pinFloatingPoint();
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || job_; });
    if (!job_) return;  // stop asked and nothing left to run
    std::function<void()> job = std::exchange(job_, nullptr);
    running_ = true;
    lock.unlock();
    std::exception_ptr error;
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    job = nullptr;  // what the job captured goes before the caller hears it is done
    lock.lock();
    running_ = false;
    error_ = error;
    cv_.notify_all();
  }
}

}  // namespace hapsim::scenarios
