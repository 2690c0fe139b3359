#pragma once
// Per-layer computation time, measured with a steady clock around each whole call.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace stylewalk::io {

class TimingStats {
 public:
  explicit TimingStats(double deadline_ms = 0.0) : deadline_ms_(deadline_ms) { samples_.reserve(1 << 16); }
  void add(double ms);
  // {calls, total_ms, median_ms, p99_ms, max_ms, deadline_misses}
  nlohmann::json summary() const;
  // The same over the last `n` samples only (deadline misses: all of them).
  nlohmann::json recent(size_t n) const;

 private:
  double deadline_ms_;
  std::vector<double> samples_;
  long misses_ = 0;
};

// Times one scope into a TimingStats.
class ScopedTimer {
 public:
  explicit ScopedTimer(TimingStats& s) : stats_(s), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    stats_.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count());
  }

 private:
  TimingStats& stats_;
  std::chrono::steady_clock::time_point start_;
};

using TimingTable = std::map<std::string, TimingStats>;
nlohmann::json summarize(const TimingTable& t);

}  // namespace stylewalk::io
