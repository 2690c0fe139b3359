#include "stylewalk/io/Worker.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace stylewalk::io {

bool lowerThreadPriority(int by) {
  // SCHED_BATCH keeps the nice value and never preempts the running thread when woken: the control loop that
  // hands a solve over is not put aside on its core by the solve it has just woken
  const sched_param none{};
  const bool batch = pthread_setschedparam(pthread_self(), SCHED_BATCH, &none) == 0;
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, tid);  // -1 is a valid value: errno tells an error
  const bool niced = errno == 0 && setpriority(PRIO_PROCESS, tid, nice + by) == 0;
  return batch && niced;
}

RealtimePriority::RealtimePriority(int priority) {
  if (priority < sched_get_priority_min(SCHED_FIFO) || priority > sched_get_priority_max(SCHED_FIFO))
    throw std::invalid_argument("RealtimePriority: priority " + std::to_string(priority) +
                                " outside SCHED_FIFO's range");
  if (pthread_getschedparam(pthread_self(), &old_policy_, &old_param_) != 0) return;
  const sched_param fifo{priority};
  granted_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &fifo) == 0;
}

RealtimePriority::~RealtimePriority() {
  if (granted_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
}

namespace {

int callersFifoPriority() {
  int policy = SCHED_OTHER;
  sched_param p{};
  return pthread_getschedparam(pthread_self(), &policy, &p) == 0 && policy == SCHED_FIFO ? p.sched_priority : 0;
}

// The worker's thread one SCHED_FIFO priority below an owner under SCHED_FIFO, else back to SCHED_BATCH (its
// nice value, set once, is kept by the kernel across the switches).
void followOwner(int owner_fifo, int& own_fifo) {
  const int want = owner_fifo > 1 ? owner_fifo - 1 : 0;
  if (want == own_fifo) return;
  const sched_param p{want};
  if (pthread_setschedparam(pthread_self(), want > 0 ? SCHED_FIFO : SCHED_BATCH, &p) == 0) own_fifo = want;
}

}  // namespace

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
  const int owner_fifo = callersFifoPriority();  // a system call: outside the lock the worker waits on
  {
    std::lock_guard lock(mutex_);
    if (pending_) throw std::logic_error("Worker::submit while a job runs");
    pending_ = true;
    owner_fifo_ = owner_fifo;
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
  lowerThreadPriority(kWorkerNice);  // refused (a sandbox): the worker runs at its owner's priority, as it would anyway
  if (on_start) on_start();
  int own_fifo = 0;
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [this] { return pending_ || stop_; });
    if (stop_) return;  // a job handed over but not started is dropped: nobody will read it
    const int owner_fifo = owner_fifo_;
    lock.unlock();
    followOwner(owner_fifo, own_fifo);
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
