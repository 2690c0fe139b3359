#include "stylewalk/io/Worker.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace stylewalk::io {

Worker::Worker(std::function<void()> job, std::function<void()> on_start)
    : job_(std::move(job)), thread_([this, on_start = std::move(on_start)] { loop(on_start); }) {}

Worker::~Worker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void Worker::submit() {
  {
    std::lock_guard lock(mutex_);
    if (pending_) throw std::logic_error("Worker::submit while a job runs");
    pending_ = true;
  }
  cv_.notify_all();
}

bool Worker::idle() {
  std::lock_guard lock(mutex_);
  return !pending_;
}

void Worker::wait() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [this] { return !pending_; });
}

double Worker::lastMs() {
  std::lock_guard lock(mutex_);
  return last_ms_;
}

void Worker::loop(const std::function<void()>& on_start) {
  if (on_start) on_start();
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return pending_ || stop_; });
    if (stop_) return;  // a job handed over but not started is dropped: nobody will read it
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    job_();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    last_ms_ = ms;
    pending_ = false;
    cv_.notify_all();
  }
}

}  // namespace stylewalk::io
