#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <utility>

#include "stylewalk/io/Worker.hpp"

using stylewalk::io::Worker;

// The owner's inputs reach the job and the job's outputs reach the owner, one job per hand-over, in order.
TEST(Worker, EachSubmitRunsTheJobOnceOnTheOwnersInputs) {
  int input = 0;
  long output = 0;
  std::thread::id job_thread, start_thread;
  Worker w([&] { output = output * 10 + input, job_thread = std::this_thread::get_id(); },
           [&] { start_thread = std::this_thread::get_id(); });
  for (int i = 1; i <= 5; ++i) {
    w.wait();
    input = i;
    w.submit();
  }
  w.wait();
  EXPECT_EQ(output, 12345);
  EXPECT_NE(job_thread, std::this_thread::get_id());
  EXPECT_EQ(job_thread, start_thread);
  EXPECT_GE(w.lastMs(), 0.0);
}

// The job runs kWorkerNice below its owner (or at the system's lowest priority, 19) as a batch thread; the
// owner keeps its own priority and policy.
TEST(Worker, TheJobRunsBelowItsOwnersPriority) {
  const auto nice = [] { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); };
  const int owner = nice(), owner_policy = sched_getscheduler(0);
  int job = 0, job_policy = -1;
  Worker w([&] { job = nice(), job_policy = sched_getscheduler(0); });
  w.submit();
  w.wait();
  EXPECT_EQ(job, std::min(owner + stylewalk::io::kWorkerNice, 19));
  EXPECT_EQ(job_policy, SCHED_BATCH);
  EXPECT_EQ(nice(), owner);
  EXPECT_EQ(sched_getscheduler(0), owner_policy);
}

// A RealtimePriority puts its thread under SCHED_FIFO where the system allows it and restores the old policy
// when it ends. A worker's jobs follow their owner as submit() finds it: one SCHED_FIFO priority below it, and
// back to SCHED_BATCH once the owner is ordinary again.
TEST(RealtimePriority, RaisesTheThreadWhileItLivesAndWorkersFollowOneBelow) {
  const auto policy = [] {
    sched_param p{};
    int policy = -1;
    EXPECT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    return std::pair{policy, p.sched_priority};
  };
  const int before = sched_getscheduler(0);
  std::pair<int, int> job{-1, -1};
  Worker w([&] { job = policy(); });
  {
    const stylewalk::io::RealtimePriority rt(40);
    EXPECT_EQ(policy(), (rt.granted() ? std::pair{SCHED_FIFO, 40} : std::pair{before, 0}));
    w.submit();
    w.wait();
    EXPECT_EQ(job, (rt.granted() ? std::pair{SCHED_FIFO, 39} : std::pair{SCHED_BATCH, 0}));
  }
  EXPECT_EQ(sched_getscheduler(0), before);
  w.submit();
  w.wait();
  EXPECT_EQ(job, (std::pair{SCHED_BATCH, 0}));
  EXPECT_THROW(stylewalk::io::RealtimePriority(0), std::invalid_argument);
  EXPECT_THROW(stylewalk::io::RealtimePriority(100), std::invalid_argument);
}

// idle() is false while a job runs and true once it is done; submitting into a running job is a logic error.
TEST(Worker, IdleTellsWhetherAJobRunsAndASecondSubmitIsRefused) {
  std::atomic<bool> release{false};
  Worker w([&] {
    while (!release) std::this_thread::yield();
  });
  EXPECT_TRUE(w.idle());
  w.submit();
  EXPECT_FALSE(w.idle());
  EXPECT_THROW(w.submit(), std::logic_error);
  release = true;
  w.wait();
  EXPECT_TRUE(w.idle());
}

// Destroying a worker while its job runs lets the job finish first.
TEST(Worker, DestructionWaitsForTheRunningJob) {
  std::atomic<bool> started{false}, finished{false};
  {
    Worker w([&] {
      started = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      finished = true;
    });
    w.submit();
    while (!started) std::this_thread::yield();
  }
  EXPECT_TRUE(finished);
}
