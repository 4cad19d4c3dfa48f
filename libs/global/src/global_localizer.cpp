#include "pm/global/global_localizer.hpp"

#include "pm/common/numeric.hpp"

#include "pm/global/rules.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace pm::global {

const char* toString(HypothesisState s) {
  switch (s) {
    case HypothesisState::kAlive: return "alive";
    case HypothesisState::kKilled: return "killed";
    case HypothesisState::kMerged: return "merged";
    case HypothesisState::kChosen: return "chosen";
  }
  return "unknown";
}

const char* toString(KillReason r) {
  switch (r) {
    case KillReason::kNone: return "";
    case KillReason::kCompass: return "compass";
    case KillReason::kCost: return "cost";
    case KillReason::kOffFree: return "off_free";
    case KillReason::kOutsideMap: return "outside_map";
  }
  return "unknown";
}

const char* toString(GlobalPhase p) {
  switch (p) {
    case GlobalPhase::kNotStarted: return "NOT_STARTED";
    case GlobalPhase::kWaitingForCompass: return "WAITING_FOR_COMPASS";
    case GlobalPhase::kConverging: return "CONVERGING";
    case GlobalPhase::kScoring: return "SCORING";
    case GlobalPhase::kDecided: return "DECIDED";
  }
  return "UNKNOWN";
}

namespace {

// Per grid block: the candidate nearest the block centre among those with clearance.
struct BlockChoice {
  double d2 = INFINITY;
  Eigen::Vector2d p;
};

std::vector<Eigen::Vector2d> chooseInBlocks(const std::vector<Eigen::Vector2d>& candidates,
                                            const field::DistanceField& field,
                                            const GlobalParams& params) {
  if (!(params.grid_spacing_m > 0)) {
    throw std::invalid_argument("global: grid_spacing_m must be > 0");
  }
  std::vector<Eigen::Vector2d> out;
  if (candidates.empty()) return out;
  // Clearance of every candidate in one batch lookup.
  // Relative to the field's origin, subtracted in double (CONVENTIONS §14).
  const Eigen::Vector2d o = field.localOrigin();
  Eigen::Matrix3Xf local(3, static_cast<Eigen::Index>(candidates.size()));
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    local.col(static_cast<Eigen::Index>(i)) << static_cast<float>(candidates[i].x() - o.x()),
        static_cast<float>(candidates[i].y() - o.y()), 0.0f;
  }
  std::vector<field::Sample> samples(candidates.size());
  field.sampleLocal(local, samples.data());
  // Blocks aligned to multiples of the spacing in the world frame, so the grid does not
  // depend on how the map was cropped.
  const double s = params.grid_spacing_m;
  std::unordered_map<std::uint64_t, BlockChoice> blocks;
  std::vector<std::uint64_t> order;  // first-seen order of the keys
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (samples[i].d < params.min_clearance_m) continue;
    const Eigen::Vector2d& p = candidates[i];
    const std::int64_t bx = saturatingFloor<std::int64_t>(p.x() / s);
    const std::int64_t by = saturatingFloor<std::int64_t>(p.y() / s);
    // CONVENTIONS §13: hash in unsigned arithmetic (a negative block shifted is UB).
    const std::uint64_t key =
        (static_cast<std::uint64_t>(by) << 32) ^ (static_cast<std::uint64_t>(bx) & 0xffffffffu);
    const Eigen::Vector2d c((bx + 0.5) * s, (by + 0.5) * s);
    auto [it, inserted] = blocks.try_emplace(key);
    if (inserted) order.push_back(key);
    const double d2 = (p - c).squaredNorm();
    // Ties (symmetric cells) go to the lower x, then lower y: independent of input order.
    if (d2 < it->second.d2 ||
        (d2 == it->second.d2 &&
         (p.y() < it->second.p.y() || (p.y() == it->second.p.y() && p.x() < it->second.p.x())))) {
      it->second = {d2, p};
    }
  }
  out.reserve(blocks.size());
  for (const std::uint64_t key : order) out.push_back(blocks[key].p);
  // Row-major, x fastest, whatever the input order.
  std::sort(out.begin(), out.end(), [s](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double ay = std::floor(a.y() / s), by = std::floor(b.y() / s);
    return ay != by ? ay < by : a.x() < b.x();
  });
  return out;
}

HypothesisSnapshot snapshot(const Hypothesis& h) {
  HypothesisSnapshot s;
  s.id = h.id;
  s.pose = h.pose;
  s.cost = h.cost;
  s.inlier_fraction = h.inlier_fraction;
  s.score = h.score;
  s.state = h.state;
  s.reason = h.reason;
  return s;
}

}  // namespace

std::vector<Eigen::Vector2d> gridPositions(const field::OccupancyGrid2D& occ,
                                           const field::DistanceField& field,
                                           const GlobalParams& params) {
  const field::GridGeometry2D& g = occ.geometry;
  if (occ.state.size() != g.cells()) {
    throw std::invalid_argument("global: occupancy size does not match its geometry");
  }
  std::vector<Eigen::Vector2d> free_positions;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (occ.state[g.index(ix, iy)] == field::kFree) {
        free_positions.emplace_back(g.cellCenterX(ix), g.cellCenterY(iy));
      }
    }
  }
  return chooseInBlocks(free_positions, field, params);
}

std::vector<Eigen::Vector2d> gridPositions(const std::vector<Eigen::Vector2d>& free_positions,
                                           const field::DistanceField& field,
                                           const GlobalParams& params) {
  return chooseInBlocks(free_positions, field, params);
}

GlobalLocalizer::GlobalLocalizer(const field::DistanceField& field, GlobalParams params,
                                 match::MatchParams match, track::OdometryModelParams odometry)
    : field_(&field),
      params_(params),
      matcher_(match),
      polish_matcher_(match),
      odometry_params_(odometry) {
  match::MatchParams m = match;
  m.rprop.max_iterations = std::max(1, params_.max_iterations_per_cycle);
  matcher_.setParams(m);
}

void GlobalLocalizer::start(const field::OccupancyGrid2D& occ, std::optional<Pose2D> seed,
                            bool use_compass) {
  std::vector<Eigen::Vector2d> pos = gridPositions(occ, *field_, params_);
  if (pos.empty()) {
    const std::size_t n_free = occ.count(field::kFree);
    std::ostringstream msg;
    msg << "global localisation: the map has no free position for a hypothesis (" << n_free
        << " free cells";
    if (n_free > 0) msg << ", none at least " << params_.min_clearance_m << " m from an obstacle";
    msg << ")";
    throw std::invalid_argument(msg.str());
  }
  begin(std::move(pos), seed, use_compass);
  free_geometry_ = occ.geometry;
  free_.assign(occ.state.size(), false);
  for (std::size_t i = 0; i < occ.state.size(); ++i) free_[i] = occ.state[i] == field::kFree;
}

void GlobalLocalizer::start(const std::vector<Eigen::Vector2d>& free_positions,
                            std::optional<Pose2D> seed, bool use_compass) {
  std::vector<Eigen::Vector2d> pos = chooseInBlocks(free_positions, *field_, params_);
  if (pos.empty()) {
    std::ostringstream msg;
    msg << "global localisation: no free position for a hypothesis (" << free_positions.size()
        << " positions given, none at least " << params_.min_clearance_m << " m from an obstacle)";
    throw std::invalid_argument(msg.str());
  }
  begin(std::move(pos), seed, use_compass);
}

void GlobalLocalizer::begin(std::vector<Eigen::Vector2d> positions, std::optional<Pose2D> seed,
                            bool use_compass) {
  positions_ = std::move(positions);
  free_.clear();
  free_geometry_ = {};
  seed_ = seed;
  started_ = true;
  want_compass_ = use_compass;
  with_compass_ = false;
  laid_ = false;
  attempt_ = 0;
  start_t_.reset();
  last_t_.reset();
  attempt_t_ = 0.0;
  live_.clear();
  convergence_.reset(0.0);
  converged_ = false;
  decision_.reset();
  held_ = 0;
  odom_last_cycle_ = odom_latest_;
}

void GlobalLocalizer::addOdometry(double /*t*/, const Pose2D& odometry) {
  odom_latest_ = odometry;
  if (!odom_last_cycle_) odom_last_cycle_ = odometry;
}

void GlobalLocalizer::addCompass(double t, double heading_rad) {
  if (!std::isfinite(t) || !std::isfinite(heading_rad)) return;
  compass_ = std::make_pair(t, wrapAngle(heading_rad + params_.compass_offset_rad));
}

std::optional<double> GlobalLocalizer::freshCompass(double t) const {
  if (!compass_ || std::abs(t - compass_->first) > params_.compass_max_age_s) return {};
  return compass_->second;
}

bool GlobalLocalizer::isFree(const Pose2D& p) const {
  const field::GridGeometry2D& g = free_geometry_;
  const double fx = (p.x - g.origin_x) / g.resolution, fy = (p.y - g.origin_y) / g.resolution;
  if (!(fx >= 0 && fy >= 0 && fx < g.width && fy < g.height)) return false;
  return free_[g.index(static_cast<int>(fx), static_cast<int>(fy))];
}

void GlobalLocalizer::layHypotheses(double t, bool with_compass, const std::string& why,
                                    GlobalCycle& out) {
  with_compass_ = with_compass;
  laid_ = true;
  attempt_t_ = t;
  live_.clear();
  convergence_.reset(t);
  converged_ = false;
  std::vector<double> headings;
  if (with_compass) {
    headings.push_back(*freshCompass(t));  // METHOD §4.1: the compass reading
  } else {
    const int n = std::max(1, params_.headings_without_compass);
    for (int k = 0; k < n; ++k) headings.push_back(wrapAngle(2.0 * kPi * k / n));
  }
  live_.reserve(positions_.size() * headings.size() + 1);
  for (const Eigen::Vector2d& p : positions_) {
    for (double th : headings) {
      Hypothesis h;
      h.pose = {p.x(), p.y(), th};
      h.id = next_id_++;
      live_.push_back(h);
    }
  }
  if (seed_) {
    Hypothesis h;
    h.pose = *seed_;
    h.id = next_id_++;
    live_.push_back(h);
  }
  out.restarted = true;
  std::ostringstream note;
  if (!why.empty()) note << why << "; ";
  note << "attempt " << attempt_ << ": " << live_.size() << " hypotheses (" << positions_.size()
       << " grid positions x " << headings.size()
       << (with_compass ? " compass heading" : " headings, no compass")
       << (seed_ ? ", plus the seed" : "") << ")";
  out.note += (out.note.empty() ? "" : "; ") + note.str();
  for (const Hypothesis& h : live_) out.hypotheses.push_back(snapshot(h));
}

void GlobalLocalizer::restart(double t, const std::string& why, GlobalCycle& out) {
  ++attempt_;
  out.attempt = attempt_;
  // A restart never uses the compass: the attempt with it failed (see GlobalParams).
  layHypotheses(t, false, why, out);
}

void GlobalLocalizer::selectPoints(const PointCloud& points, std::size_t n) {
  const std::size_t all = static_cast<std::size_t>(points.cols());
  if (n >= all) {
    subset_ = points;
    return;
  }
  // Evenly spread over the scan, so every part of the field of view keeps its share.
  subset_.resize(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min(all - 1, static_cast<std::size_t>((i + 0.5) * all / n));
    subset_.col(static_cast<Eigen::Index>(i)) = points.col(static_cast<Eigen::Index>(k));
  }
}

bool GlobalLocalizer::polish(Hypothesis& w, const PointCloud& points, GlobalDecision* d,
                             std::string* why) {
  d->hypothesis_pose = d->pose = w.pose;
  d->hypothesis_id = w.id;
  d->score = w.score;
  d->survivors = static_cast<int>(live_.size());
  d->cost = w.cost;
  d->inlier_fraction = w.inlier_fraction;
  const double sxy = params_.decision_sigma_fraction * params_.d_merge_m;
  const double sth = params_.decision_sigma_fraction * params_.alpha_merge_rad;
  d->covariance = Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
  if (params_.polish_radius_m < 0) return true;

  const double r = params_.polish_radius_m;
  const double step = params_.polish_step_m > 0 ? params_.polish_step_m : std::max(r, 1.0);
  const double hr = std::max(0.0, params_.polish_heading_rad);
  const double hstep =
      params_.polish_heading_step_rad > 0 ? params_.polish_heading_step_rad : std::max(hr, 1.0);
  const int nxy = static_cast<int>(std::floor(r / step + 1e-9));
  const int nth = static_cast<int>(std::floor(hr / hstep + 1e-9));
  std::vector<match::MatchResult> results;
  for (int iy = -nxy; iy <= nxy; ++iy) {
    for (int ix = -nxy; ix <= nxy; ++ix) {
      const double dx = ix * step, dy = iy * step;
      if (dx * dx + dy * dy > r * r + 1e-9) continue;
      for (int it = -nth; it <= nth; ++it) {
        const Pose2D start{w.pose.x + dx, w.pose.y + dy, wrapAngle(w.pose.theta + it * hstep)};
        match::MatchResult m = polish_matcher_.match(*field_, points, start);
        if (m.ok()) results.push_back(std::move(m));
      }
    }
  }
  if (results.empty()) return true;
  const auto best = std::min_element(
      results.begin(), results.end(),
      [](const match::MatchResult& a, const match::MatchResult& b) { return a.cost < b.cost; });
  // The winner moves to the best minimum of its neighbourhood, held or not.
  w.pose = d->pose = best->pose;
  d->match_covariance = best->covariance;
  d->cost = best->cost;
  d->inlier_fraction = best->inlier_fraction;
  for (const match::MatchResult& m : results) {
    const double dist = std::hypot(m.pose.x - best->pose.x, m.pose.y - best->pose.y);
    const double dth = std::abs(wrapAngle(m.pose.theta - best->pose.theta));
    if (dist < params_.polish_distinct_m && dth < params_.polish_distinct_rad) continue;
    if (best->cost > params_.score_ratio * m.cost) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "decision held: hypothesis " << w.id << " has a rival minimum " << dist << " m, "
          << rad2deg(dth) << " deg away with cost " << m.cost << " (best " << best->cost << ")";
      *why = msg.str();
      return false;
    }
  }
  return true;
}

GlobalCycle GlobalLocalizer::addScan(double t, const PointCloud& points) {
  GlobalCycle out;
  out.t = t;
  out.attempt = attempt_;
  if (!started_) {
    out.note = "global localisation not started";
    return out;
  }
  if (decision_) {
    out.phase = GlobalPhase::kDecided;
    out.with_compass = with_compass_;
    out.decision = decision_;
    out.converged = converged_;
    return out;
  }
  if (!start_t_) start_t_ = t;
  const double dt = last_t_ ? std::max(0.0, t - *last_t_) : 0.0;
  last_t_ = t;
  // METHOD §3 odometry increment since the previous cycle.
  track::OdometryIncrement inc;
  if (odom_latest_ && odom_last_cycle_)
    inc = track::incrementBetween(*odom_last_cycle_, *odom_latest_);
  odom_last_cycle_ = odom_latest_;

  if (!laid_) {
    if (!want_compass_) {
      layHypotheses(t, false, "", out);
    } else if (freshCompass(t)) {
      layHypotheses(t, true, "", out);
    } else if (t - *start_t_ >= params_.compass_wait_s) {
      std::ostringstream why;
      why << "no compass reading within compass_wait_s = " << params_.compass_wait_s
          << " s: running without the compass";
      layHypotheses(t, false, why.str(), out);
    } else {
      out.phase = GlobalPhase::kWaitingForCompass;
      out.with_compass = true;
      out.note = "waiting for a compass reading";
      return out;
    }
    out.hypotheses.clear();  // matched below, reported with their states after this cycle
    inc = {};                // laid at this scan's time: nothing to propagate
  }

  const bool empty_scan = points.cols() == 0;
  const std::size_t all_points = static_cast<std::size_t>(points.cols());
  const std::size_t live0 = std::max<std::size_t>(1, live_.size());
  std::size_t n = static_cast<std::size_t>(std::max(0, params_.cycle_point_budget)) / live0;
  n = std::max(n, static_cast<std::size_t>(std::max(1, params_.min_points_per_hypothesis)));
  if (params_.max_points_per_hypothesis > 0) {
    n = std::min(n, static_cast<std::size_t>(params_.max_points_per_hypothesis));
  }
  selectPoints(points, n);
  out.points = std::min(n, all_points);

  const std::optional<double> compass = with_compass_ ? freshCompass(t) : std::nullopt;
  const double a_cost = lowPassGain(dt, params_.cost_filter_tau_s);
  const bool use_free = !free_.empty() && params_.off_free_time_s > 0;
  std::size_t killed = 0, counted = 0;
  const auto kill = [&](Hypothesis& h, KillReason why) {
    h.state = HypothesisState::kKilled;
    h.reason = why;
    out.hypotheses.push_back(snapshot(h));
    ++killed;
    counted += why == KillReason::kCompass || params_.convergence_counts_extensions;
  };

  for (Hypothesis& h : live_) {
    // METHOD §4.2.1: kill on the filtered compass difference.
    if (compass && compassRuleKills(h, *compass, dt, t, params_)) {
      kill(h, KillReason::kCompass);
      continue;
    }
    // METHOD §4.2.2: odometry propagation with the model of METHOD §3 (its covariance is
    // not kept: the match result is the hypothesis' new pose), then Perfect Match.
    track::EkfState s;
    s.pose = h.pose;
    track::predict(s, inc, odometry_params_);
    h.pose = s.pose;
    if (empty_scan) continue;
    const match::MatchResult r = matcher_.match(*field_, subset_, h.pose);
    if (r.status == match::MatchStatus::kOutsideMap) {
      kill(h, KillReason::kOutsideMap);
      continue;
    }
    if (!r.ok()) continue;
    h.pose = r.pose;
    h.cost = r.cost;
    h.inlier_fraction = static_cast<float>(r.inlier_fraction);
    const double mean = r.points_used ? r.cost / static_cast<double>(r.points_used) : 0.0;
    if (h.mean_cost_filtered < 0) {
      h.mean_cost_filtered = static_cast<float>(mean);
    } else {
      h.mean_cost_filtered += static_cast<float>(a_cost * (mean - h.mean_cost_filtered));
    }
    if (use_free) {
      if (isFree(h.pose)) {
        h.off_free_since = NAN;
      } else {
        if (std::isnan(h.off_free_since)) h.off_free_since = t;
        if (t - h.off_free_since >= params_.off_free_time_s) {
          kill(h, KillReason::kOffFree);
          continue;
        }
      }
    }
  }
  // Pruning by cost against the best live hypothesis (extension).
  if (params_.prune_cost_ratio > 0 && !empty_scan) {
    float best = INFINITY;
    for (const Hypothesis& h : live_) {
      if (h.state == HypothesisState::kAlive && h.mean_cost_filtered >= 0) {
        best = std::min(best, h.mean_cost_filtered);
      }
    }
    const double limit = params_.prune_cost_ratio * best + params_.prune_cost_margin;
    for (Hypothesis& h : live_) {
      if (h.state != HypothesisState::kAlive || h.mean_cost_filtered < 0) continue;
      if (h.mean_cost_filtered > limit) {
        if (std::isnan(h.cost_since)) h.cost_since = t;
        if (t - h.cost_since >= params_.prune_time_s) kill(h, KillReason::kCost);
      } else {
        h.cost_since = NAN;
      }
    }
  }
  live_.erase(
      std::remove_if(live_.begin(), live_.end(),
                     [](const Hypothesis& h) { return h.state != HypothesisState::kAlive; }),
      live_.end());

  // METHOD §4.2.3 merge.
  std::size_t merged = 0;
  if (!empty_scan) {
    for (const MergeRecord& m : mergeHypotheses(live_, params_)) {
      HypothesisSnapshot snap = snapshot(m.merged);
      snap.merged_into = m.into;
      out.hypotheses.push_back(snap);
      ++merged;
    }
  }
  out.killed = killed;
  out.merged = merged;

  // METHOD §4.2.4 convergence.
  converged_ = convergence_.add(t, counted + merged, params_);

  // METHOD §4.2.5: after convergence, the hypothesis whose cost is at most score_ratio x
  // every other's scores a point; the first at h_score is the robot's pose.
  Hypothesis* chosen = nullptr;
  if (converged_ && !empty_scan) {
    const std::size_t i = scoreCycle(live_, params_);
    if (i != kNone && live_[i].score >= params_.h_score) chosen = &live_[i];
  }
  if (chosen) {
    GlobalDecision d;
    std::string why;
    if (polish(*chosen, points, &d, &why)) {
      chosen->state = HypothesisState::kChosen;
      d.held = held_;
      decision_ = d;
    } else {
      // It has to earn its h_score points again, with the robot seeing more meanwhile.
      ++held_;
      chosen->score = 0;
      out.note += (out.note.empty() ? "" : "; ") + why;
    }
  }
  for (const Hypothesis& h : live_) out.hypotheses.push_back(snapshot(h));

  out.with_compass = with_compass_;
  out.converged = converged_;
  out.live = live_.size();
  out.phase = decision_ ? GlobalPhase::kDecided
                        : (converged_ ? GlobalPhase::kScoring : GlobalPhase::kConverging);
  out.decision = decision_;
  if (decision_) return out;

  // Restarts: every hypothesis died, or the compass attempt took too long.
  if (live_.empty()) {
    std::ostringstream why;
    why << "all hypotheses died (" << killed << " killed in the last cycle): restart"
        << (with_compass_ ? " without the compass" : "");
    restart(t, why.str(), out);
    out.live = live_.size();
    out.phase = GlobalPhase::kConverging;
    out.converged = false;
    out.with_compass = with_compass_;
  } else if (with_compass_ && t - attempt_t_ >= params_.compass_attempt_timeout_s) {
    std::ostringstream why;
    why << "no decision within compass_attempt_timeout_s = " << params_.compass_attempt_timeout_s
        << " s with the compass: restart without it";
    restart(t, why.str(), out);
    out.live = live_.size();
    out.phase = GlobalPhase::kConverging;
    out.converged = false;
    out.with_compass = with_compass_;
  }
  return out;
}

}  // namespace pm::global
