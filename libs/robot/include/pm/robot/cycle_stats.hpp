#pragma once
// Cycle-time accounting for the fixed-period loop: deadline misses and percentiles of the
// time a cycle's work took, in bounded memory (a robot runs for hours). No clock here:
// the loop measures and calls add().

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pm::robot {

class CycleStats {
 public:
  // Durations are kept in 10 us bins up to 2 s (exact beyond, in a short list), so a
  // percentile is exact to 10 us.
  static constexpr double kBinUs = 10.0;
  static constexpr std::size_t kBins = 200000;

  void add(double work_us, bool missed_deadline);
  std::size_t cycles() const { return cycles_; }
  std::size_t missed() const { return missed_; }
  double maxUs() const { return max_us_; }
  double meanUs() const { return cycles_ ? sum_us_ / static_cast<double>(cycles_) : 0.0; }
  // The smallest bin top with at least q of the cycles at or below it (q in [0, 1]);
  // the exact maximum for q = 1; 0 without cycles.
  double percentileUs(double q) const;
  // "cycles 1234, deadline misses 2 (0.16 %), cycle time p50 0.41 ms, p99 1.20 ms, max 3.02 ms"
  std::string summary() const;

 private:
  std::vector<std::uint32_t> bins_ = std::vector<std::uint32_t>(kBins, 0);
  std::vector<double> beyond_;  // durations >= 2 s
  std::size_t cycles_ = 0, missed_ = 0;
  double max_us_ = 0.0, sum_us_ = 0.0;
};

}  // namespace pm::robot
