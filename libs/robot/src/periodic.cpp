#include "pm/robot/periodic.hpp"

#include <thread>

namespace pm::robot {

PeriodicTimer::PeriodicTimer(std::chrono::microseconds period) : period_(period) {}

void PeriodicTimer::beginCycle() {
  cycle_start_ = Clock::now();
  if (!started_) {
    started_ = true;
    next_deadline_ = cycle_start_ + period_;
  }
}

PeriodicTimer::CycleEnd PeriodicTimer::endCycleAndWait() {
  const Clock::time_point end = Clock::now();
  CycleEnd r;
  r.work_us = std::chrono::duration<double, std::micro>(end - cycle_start_).count();
  r.missed = end > next_deadline_;
  while (next_deadline_ <= end) {
    next_deadline_ += period_;
    ++r.skipped_periods;
  }
  if (r.skipped_periods > 0) --r.skipped_periods;  // the one that was due is not skipped
  std::this_thread::sleep_until(next_deadline_);
  next_deadline_ += period_;
  return r;
}

}  // namespace pm::robot
