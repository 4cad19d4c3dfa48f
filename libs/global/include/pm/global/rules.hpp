#pragma once
// The rules of METHOD §4.2 as functions on a hypothesis set, so each can be checked on a
// constructed set (tests/global) and GlobalLocalizer stays a loop that calls them.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <utility>
#include <vector>

#include "pm/global/types.hpp"

namespace pm::global {

// Gain of a first-order low-pass filter with time constant tau over dt: 0 for dt <= 0,
// 1 (no filtering) for tau <= 0.
double lowPassGain(double dt, double tau);

// METHOD §4.2.1, one cycle: low-pass filters |heading - compass| (time constant
// compass_filter_tau_s, dt since the last cycle) and returns true when the filtered
// difference has been above alpha_lost for at least t_lost (the hypothesis must die).
bool compassRuleKills(Hypothesis& h, double compass_heading_rad, double dt, double t,
                      const GlobalParams& params);

// METHOD §4.2.3: hypotheses closer than d_merge with heading difference below alpha_merge
// become one, the lower-cost one kept: greedy from the lowest cost, each hypothesis joins
// the cheapest kept one within reach or is kept. Merged hypotheses leave `live`.
struct MergeRecord {
  Hypothesis merged;   // as it was, state kMerged
  std::uint32_t into;  // id of the hypothesis it joined
};
std::vector<MergeRecord> mergeHypotheses(std::vector<Hypothesis>& live, const GlobalParams& params);

// METHOD §4.2.4: converged once, over the last t_conv (and at least t_conv after the
// start), at most delta_h hypotheses were removed. Stays converged until reset.
class ConvergenceMonitor {
 public:
  void reset(double t_start);
  // Removals of the cycle at time t; returns converged().
  bool add(double t, std::size_t removals, const GlobalParams& params);
  bool converged() const { return converged_; }

 private:
  double t_start_ = 0.0;
  bool converged_ = false;
  std::deque<std::pair<double, std::size_t>> window_;
};

// METHOD §4.2.5, one cycle: the hypothesis whose cost is at most score_ratio times the
// cost of every other live hypothesis, with an inlier fraction of at least
// score_min_inlier_fraction, gains a point. Returns its index, or npos when none scores.
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
std::size_t scoreCycle(std::vector<Hypothesis>& live, const GlobalParams& params);

}  // namespace pm::global
