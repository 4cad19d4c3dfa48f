#pragma once
// The rules of METHOD §4.2, each a function on a hypothesis set (checked on constructed
// sets in libs/global/tests) and, for GlobalLocalizer's cycle, a small rule object: one
// policy per rule, composed by the cycle as small_gicp composes its registration
// policies. The per-hypothesis kill rules share one shape, check(h, cycle) -> the reason
// the hypothesis dies or kNone; the set rules (prune by cost, merge, score) take the set.
// The objects hold pointers to the parameters and are made for each cycle.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "pm/field/grid2d.hpp"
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

// Extension (issue 27), the margin rule's view of a set: the live hypothesis with the
// lowest windowed cost (Hypothesis::window_cost, the per-point cost filtered over
// margin_window_s) and the ratio of that cost to the next lowest (0 when it is alone).
// Hypotheses not matched yet (window_cost < 0) take no part; best is kNone when none is.
struct MarginView {
  std::size_t best = kNone;
  double ratio = 0.0;
};
MarginView marginOf(const std::vector<Hypothesis>& live);

// The margin rule on `view` (marginOf(live), one per cycle): the best is chosen when
// ratio <= margin_ratio, its inlier fraction is at least score_min_inlier_fraction and
// age_s (since the hypotheses were laid) at least margin_min_time_s. Returns its index, or
// kNone.
std::size_t marginChoice(const std::vector<Hypothesis>& live, const MarginView& view,
                         double age_s, const GlobalParams& params);

// The margin held (issue 27): the margin rule's best is also chosen once it has stayed the
// best, within margin_hold_ratio of every other live hypothesis and with its inlier
// fraction at least score_min_inlier_fraction, in every cycle for margin_hold_s (from
// margin_min_time_s after the hypotheses were laid; the same hypothesis throughout, by
// id). margin_hold_s = 0 turns it off. Fed every cycle with that cycle's view
// (marginOf(live)); reset when the hypotheses are laid again or the polish holds a
// decision back.
class MarginHold {
 public:
  std::size_t update(const std::vector<Hypothesis>& live, const MarginView& view, double t,
                     double age_s, const GlobalParams& params);
  void reset() { id_.reset(); }

 private:
  std::optional<std::uint32_t> id_;  // the best of the current run of cycles
  double since_ = 0.0;               // the run's first cycle
};

// ---- The rule objects of one cycle -------------------------------------------------

// What a cycle's rules know besides the hypothesis: the log time, the time since the
// previous cycle, and the compass reading when this attempt uses one and it is fresh.
struct CycleContext {
  double t = 0.0;
  double dt = 0.0;
  std::optional<double> compass;  // heading in the map frame
};

// METHOD §4.2.1: the filtered compass difference above alpha_lost for t_lost.
struct CompassRule {
  const GlobalParams* params;
  KillReason check(Hypothesis& h, const CycleContext& c) const {
    return c.compass && compassRuleKills(h, *c.compass, c.dt, c.t, *params) ? KillReason::kCompass
                                                                           : KillReason::kNone;
  }
};

// Extension (issue 27): with a prior region, a hypothesis whose start (its pose taken back
// by `back`, the inverse of the odometry since the hypotheses were laid) lies more than
// prior_margin_m outside the region dies at once. Off without a region.
struct PriorRule {
  const GlobalParams* params;
  Pose2D back;
  KillReason check(const Hypothesis& h) const {
    if (!params->hasPriorRegion()) return KillReason::kNone;
    const Pose2D start = compose(h.pose, back);
    return params->priorRulesOutStart(start.x, start.y) ? KillReason::kOutsidePrior
                                                        : KillReason::kNone;
  }
};

// The map's free cells, for the off-free rule (empty without a grid).
class FreeMask {
 public:
  FreeMask() = default;
  explicit FreeMask(const field::OccupancyGrid2D& occupancy);
  bool empty() const { return free_.empty(); }
  bool isFree(const Pose2D& p) const;  // false outside the grid

 private:
  field::GridGeometry2D geometry_;
  std::vector<bool> free_;
};

// Extension: a hypothesis off the map's free cells for off_free_time_s dies. Off without
// a grid (start() from a list of positions) or with off_free_time_s <= 0.
struct OffFreeRule {
  const GlobalParams* params;
  const FreeMask* mask;
  bool enabled() const { return !mask->empty() && params->off_free_time_s > 0; }
  KillReason check(Hypothesis& h, const CycleContext& c) const;
};

// Extension, pruning by cost: the filtered per-point cost above prune_cost_ratio x the
// best live one + prune_cost_margin for prune_time_s kills.
// `kill` is called for each hypothesis that dies.
struct CostPruneRule {
  const GlobalParams* params;
  template <typename Kill>
  void apply(std::vector<Hypothesis>& live, const CycleContext& c, Kill&& kill) const;
};

// METHOD §4.2.3 and §4.2.5 as set rules of the cycle.
struct MergeRule {
  const GlobalParams* params;
  std::vector<MergeRecord> apply(std::vector<Hypothesis>& live) const {
    return mergeHypotheses(live, *params);
  }
};
struct ScoringRule {
  const GlobalParams* params;
  // The hypothesis that reached h_score this cycle, or nullptr.
  Hypothesis* apply(std::vector<Hypothesis>& live) const {
    const std::size_t i = scoreCycle(live, *params);
    return i != kNone && live[i].score >= params->h_score ? &live[i] : nullptr;
  }
};

template <typename Kill>
void CostPruneRule::apply(std::vector<Hypothesis>& live, const CycleContext& c,
                          Kill&& kill) const {
  float best = std::numeric_limits<float>::infinity();
  for (const Hypothesis& h : live) {
    if (h.state == HypothesisState::kAlive && h.mean_cost_filtered >= 0) {
      best = std::min(best, h.mean_cost_filtered);
    }
  }
  const double limit = params->prune_cost_ratio * best + params->prune_cost_margin;
  for (Hypothesis& h : live) {
    if (h.state != HypothesisState::kAlive || h.mean_cost_filtered < 0) continue;
    if (h.mean_cost_filtered > limit) {
      if (std::isnan(h.cost_since)) h.cost_since = c.t;
      if (c.t - h.cost_since >= params->prune_time_s) kill(h, KillReason::kCost);
    } else {
      h.cost_since = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

}  // namespace pm::global
