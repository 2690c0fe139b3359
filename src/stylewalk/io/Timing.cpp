#include "stylewalk/io/Timing.hpp"

#include <algorithm>
#include <cmath>

namespace stylewalk::io {

void TimingStats::add(double ms) {
  samples_.push_back(ms);
  if (deadline_ms_ > 0 && ms > deadline_ms_) ++misses_;
}

nlohmann::json TimingStats::summary() const { return recent(samples_.size()); }

nlohmann::json TimingStats::recent(size_t n) const {
  std::vector<double> s(samples_.end() - static_cast<long>(std::min(n, samples_.size())), samples_.end());
  std::sort(s.begin(), s.end());
  auto quantile = [&](double q) {
    if (s.empty()) return 0.0;
    return s[std::min(s.size() - 1, static_cast<size_t>(std::ceil(q * static_cast<double>(s.size()))) - (q > 0))];
  };
  double total = 0;
  for (double v : s) total += v;
  return {{"calls", s.size()},
          {"total_ms", total},
          {"median_ms", quantile(0.5)},
          {"p99_ms", quantile(0.99)},
          {"max_ms", s.empty() ? 0.0 : s.back()},
          {"deadline_misses", misses_}};
}

nlohmann::json summarize(const TimingTable& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, stats] : t) j[name] = stats.summary();
  return j;
}

}  // namespace stylewalk::io
