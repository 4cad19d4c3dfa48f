#include "pm/robot/cycle_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pm::robot {

void CycleStats::add(double work_us, bool missed_deadline) {
  work_us = std::max(0.0, work_us);
  ++cycles_;
  missed_ += missed_deadline;
  max_us_ = std::max(max_us_, work_us);
  sum_us_ += work_us;
  const double bin = std::floor(work_us / kBinUs);
  if (bin < static_cast<double>(kBins)) {
    ++bins_[static_cast<std::size_t>(bin)];
  } else {
    beyond_.push_back(work_us);
  }
}

double CycleStats::percentileUs(double q) const {
  if (cycles_ == 0) return 0.0;
  if (q >= 1.0) return max_us_;
  const double need = std::max(1.0, std::ceil(q * static_cast<double>(cycles_)));
  double seen = 0.0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= need) return std::min(max_us_, (static_cast<double>(i) + 1.0) * kBinUs);
  }
  std::vector<double> rest = beyond_;
  std::sort(rest.begin(), rest.end());
  const std::size_t k = static_cast<std::size_t>(need - seen) - 1;
  return rest[std::min(k, rest.size() - 1)];
}

std::string CycleStats::summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "cycles %zu, deadline misses %zu (%.2f %%), cycle time p50 %.2f ms, p99 %.2f ms, "
                "max %.2f ms",
                cycles_, missed_, cycles_ ? 100.0 * double(missed_) / double(cycles_) : 0.0,
                percentileUs(0.5) / 1e3, percentileUs(0.99) / 1e3, max_us_ / 1e3);
  return buf;
}

}  // namespace pm::robot
