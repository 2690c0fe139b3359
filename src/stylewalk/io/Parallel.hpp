#pragma once
// Independent jobs over a few threads: the one pool of the offline tools (retargeting a folder of clips, the
// style evaluation's walks).
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace stylewalk::io {

// Runs job(i, slot) for every i in [0, n) on min(threads, n) threads (at least one); `slot` is the thread's index,
// for what each thread keeps of its own (a retargeter, a child process's slot). The first exception stops the
// jobs not yet started and is rethrown once every thread has stopped.
template <typename Job>
void parallelFor(int n, int threads, const Job& job) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (int s = 0; s < std::max(1, std::min(threads, n)); ++s)
    pool.emplace_back([&, s] {
      for (int i; (i = next++) < n;) {
        try {
          job(i, s);
        } catch (...) {
          std::lock_guard lock(error_mutex);
          if (!error) error = std::current_exception();
          next = n;
        }
      }
    });
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace stylewalk::io
