#pragma once
// The fixed-period cycle on the monotonic clock (std::chrono::steady_clock): deadlines at
// start + k * period; a cycle whose work ends after its deadline is a miss, and the next
// cycle starts at the next deadline still ahead (no burst of catch-up cycles).

#include <chrono>
#include <cstdint>

namespace pm::robot {

class PeriodicTimer {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PeriodicTimer(std::chrono::microseconds period);
  // Marks the start of a cycle's work (call once per cycle, first).
  void beginCycle();
  // Ends the work: returns its duration in us and whether it overran the deadline, then
  // sleeps until the next deadline.
  struct CycleEnd {
    double work_us = 0.0;
    bool missed = false;
    std::int64_t skipped_periods = 0;
  };
  CycleEnd endCycleAndWait();
  std::chrono::microseconds period() const { return period_; }

 private:
  std::chrono::microseconds period_;
  Clock::time_point next_deadline_;
  Clock::time_point cycle_start_;
  bool started_ = false;
};

}  // namespace pm::robot
