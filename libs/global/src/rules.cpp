#include "pm/global/rules.hpp"

#include "pm/common/numeric.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace pm::global {

double lowPassGain(double dt, double tau) {
  if (dt <= 0) return 0.0;
  if (tau <= 0) return 1.0;
  return 1.0 - std::exp(-dt / tau);
}

bool compassRuleKills(Hypothesis& h, double compass, double dt, double t, const GlobalParams& p) {
  const double diff = std::abs(wrapAngle(h.pose.theta - compass));
  const double gain = lowPassGain(dt, p.compass_filter_tau_s);
  h.compass_diff_filtered += static_cast<float>(gain * (diff - h.compass_diff_filtered));
  if (h.compass_diff_filtered <= p.alpha_lost_rad) {
    h.compass_since = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  if (std::isnan(h.compass_since)) h.compass_since = t;
  return t - h.compass_since >= p.t_lost_s;
}

std::vector<MergeRecord> mergeHypotheses(std::vector<Hypothesis>& live, const GlobalParams& p) {
  // Greedy from the lowest cost; a spatial hash with d_merge cells keeps it linear in the
  // number of hypotheses (thousands at the start without a compass).
  std::vector<std::size_t> order(live.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&live](std::size_t a, std::size_t b) { return live[a].cost < live[b].cost; });
  const double cell = std::max(p.d_merge_m, 1e-6);
  const double d2max = p.d_merge_m * p.d_merge_m;
  // CONVENTIONS §13: hash in unsigned arithmetic (a negative cell shifted is UB).
  const auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cy) << 32) ^ (static_cast<std::uint64_t>(cx) & 0xffffffffu);
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> kept;
  std::vector<std::uint32_t> into(live.size(), 0);
  std::vector<std::size_t> rank(live.size());
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  for (std::size_t i : order) {
    const Hypothesis& h = live[i];
    const std::int64_t cx = saturatingFloor<std::int64_t>(h.pose.x / cell);
    const std::int64_t cy = saturatingFloor<std::int64_t>(h.pose.y / cell);
    // Of the kept hypotheses within reach, it joins the cheapest (the first kept).
    std::size_t found = live.size();
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = kept.find(key(cx + dx, cy + dy));
        if (it == kept.end()) continue;
        for (std::size_t j : it->second) {
          const Hypothesis& k = live[j];
          const double ex = k.pose.x - h.pose.x, ey = k.pose.y - h.pose.y;
          if (ex * ex + ey * ey < d2max &&
              std::abs(wrapAngle(k.pose.theta - h.pose.theta)) < p.alpha_merge_rad &&
              (found == live.size() || rank[j] < rank[found])) {
            found = j;
          }
        }
      }
    }
    if (found < live.size()) {
      into[i] = live[found].id;
    } else {
      kept[key(cx, cy)].push_back(i);
    }
  }
  std::vector<MergeRecord> merged;
  std::vector<Hypothesis> survivors;
  survivors.reserve(live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    if (into[i]) {
      Hypothesis h = live[i];
      h.state = HypothesisState::kMerged;
      merged.push_back({h, into[i]});
    } else {
      survivors.push_back(live[i]);
    }
  }
  live = std::move(survivors);
  return merged;
}

void ConvergenceMonitor::reset(double t_start) {
  t_start_ = t_start;
  converged_ = false;
  window_.clear();
}

bool ConvergenceMonitor::add(double t, std::size_t removals, const GlobalParams& p) {
  window_.emplace_back(t, removals);
  while (!window_.empty() && window_.front().first <= t - p.t_conv_s) window_.pop_front();
  if (!converged_ && t - t_start_ >= p.t_conv_s) {
    std::size_t sum = 0;
    for (const auto& w : window_) sum += w.second;
    converged_ = sum <= static_cast<std::size_t>(std::max(0, p.delta_h));
  }
  return converged_;
}

std::size_t scoreCycle(std::vector<Hypothesis>& live, const GlobalParams& p) {
  if (live.empty()) return kNone;
  std::size_t best = 0;
  for (std::size_t i = 1; i < live.size(); ++i) {
    if (live[i].cost < live[best].cost) best = i;
  }
  double others = INFINITY;
  for (std::size_t i = 0; i < live.size(); ++i) {
    if (i != best) others = std::min(others, live[i].cost);
  }
  Hypothesis& b = live[best];
  if (b.cost > p.score_ratio * others || b.inlier_fraction < p.score_min_inlier_fraction) {
    return kNone;
  }
  ++b.score;
  return best;
}

MarginView marginOf(const std::vector<Hypothesis>& live) {
  MarginView v;
  double best = INFINITY, second = INFINITY;
  for (std::size_t i = 0; i < live.size(); ++i) {
    const double c = live[i].window_cost;
    if (live[i].state != HypothesisState::kAlive || c < 0) continue;
    if (c < best) {
      second = best;
      best = c;
      v.best = i;
    } else if (c < second) {
      second = c;
    }
  }
  if (v.best == kNone) return v;
  // A perfect fit against a perfect fit is no margin; a perfect fit alone is.
  v.ratio = std::isinf(second) ? 0.0 : (second > 0 ? best / second : 1.0);
  return v;
}

std::size_t marginChoice(const std::vector<Hypothesis>& live, const MarginView& v,
                         double age_s, const GlobalParams& p) {
  if (age_s < p.margin_min_time_s) return kNone;
  if (v.best == kNone || v.ratio > p.margin_ratio ||
      live[v.best].inlier_fraction < p.score_min_inlier_fraction) {
    return kNone;
  }
  return v.best;
}

std::size_t MarginHold::update(const std::vector<Hypothesis>& live, const MarginView& v,
                               double t, double age_s, const GlobalParams& p) {
  if (p.margin_hold_s <= 0 || age_s < p.margin_min_time_s || v.best == kNone ||
      v.ratio > p.margin_hold_ratio ||
      live[v.best].inlier_fraction < p.score_min_inlier_fraction) {
    reset();
    return kNone;
  }
  if (id_ != live[v.best].id) {
    id_ = live[v.best].id;
    since_ = t;
  }
  return t - since_ >= p.margin_hold_s ? v.best : kNone;
}

FreeMask::FreeMask(const field::OccupancyGrid2D& occ)
    : geometry_(occ.geometry), free_(occ.state.size(), false) {
  // A mapped grid's pages go back as the walk passes (CellStates::releaseResident).
  constexpr std::size_t kRelease = std::size_t{16} << 20;
  for (std::size_t i = 0; i < occ.state.size(); ++i) {
    free_[i] = occ.state[i] == field::kFree;
    if (i % kRelease == kRelease - 1) occ.state.releaseResident();
  }
}

bool FreeMask::isFree(const Pose2D& p) const {
  const field::GridGeometry2D& g = geometry_;
  const double fx = (p.x - g.origin_x) / g.resolution, fy = (p.y - g.origin_y) / g.resolution;
  if (!(fx >= 0 && fy >= 0 && fx < g.width && fy < g.height)) return false;
  return free_[g.index(static_cast<int>(fx), static_cast<int>(fy))];
}

KillReason OffFreeRule::check(Hypothesis& h, const CycleContext& c) const {
  if (!enabled()) return KillReason::kNone;
  if (mask->isFree(h.pose)) {
    h.off_free_since = std::numeric_limits<double>::quiet_NaN();
    return KillReason::kNone;
  }
  if (std::isnan(h.off_free_since)) h.off_free_since = c.t;
  return c.t - h.off_free_since >= params->off_free_time_s ? KillReason::kOffFree
                                                           : KillReason::kNone;
}

}  // namespace pm::global
