#include "pm/track/tracker_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace pm::track {

ScanInterval ScanClock::next(double t, const OdometryCheckParams& p) {
  ScanInterval out;
  out.dt = last_t_ ? t - *last_t_ : std::nan("");
  last_t_ = t;
  if (typical_dt_) out.typical_dt = *typical_dt_;
  const double dt_step = std::isfinite(out.dt) ? std::max(out.dt, p.min_step_dt_s) : out.dt;
  out.after_gap = std::isfinite(dt_step) && typical_dt_ && dt_step > p.gap_factor * *typical_dt_;
  if (std::isfinite(dt_step) && !out.after_gap) {
    typical_dt_ = typical_dt_ ? *typical_dt_ + 0.05 * (dt_step - *typical_dt_) : dt_step;
  }
  return out;
}

void OdometryFeed::add(double t, const Pose2D& odometry) {
  if (latest_t_ && t < *latest_t_) {
    time_fault_ = OdometryFault::kTimeBackward;
  } else if (latest_t_ && t == *latest_t_ && latest_ &&
             !(odometry.x == latest_->x && odometry.y == latest_->y &&
               odometry.theta == latest_->theta)) {
    time_fault_ = OdometryFault::kTimeRepeated;
  }
  latest_t_ = t;
  latest_ = odometry;
  if (!last_step_) last_step_ = odometry;
}

std::optional<OdometryIncrement> OdometryFeed::take(bool omnidirectional) {
  if (!latest_ || !last_step_) return std::nullopt;
  const OdometryIncrement inc = incrementBetween(*last_step_, *latest_, omnidirectional);
  last_step_ = latest_;
  return inc;
}

OdometryFault OdometryFeed::takeTimeFault() {
  return std::exchange(time_fault_, OdometryFault::kNone);
}

Eigen::Vector3d noOdometryVariances(const TrackingParams& p) {
  const double sxy = p.no_odometry_sigma_xy_m, sth = p.no_odometry_sigma_theta_rad;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth);
}

void predictStep(EkfState& state, const std::optional<OdometryIncrement>& inc,
                 const TrackerParams& p) {
  if (inc) {
    predict(state, *inc, p.odometry);
  } else {
    predictStatic(state, noOdometryVariances(p.tracking).asDiagonal());
  }
}

void effectivePoints(match::MatchResult& m, const TrackingParams& p) {
  if (!(p.match_effective_points > 0) || !m.ok()) return;
  const double inliers = m.inlier_fraction * static_cast<double>(m.points_used);
  if (inliers > p.match_effective_points) m.covariance *= inliers / p.match_effective_points;
}

std::string describe(Refusal r, const match::MatchResult& m) {
  switch (r) {
    case Refusal::kNone: return "";
    case Refusal::kMatchFailed: return "match failed: " + m.reason;
    case Refusal::kTooFewPoints: return "too few points";
    case Refusal::kFewInliers: return "inlier fraction below min_inlier_fraction";
    case Refusal::kCorrectionXy: return "correction above max_correction_xy_m";
    case Refusal::kCorrectionTheta: return "correction above max_correction_theta_deg";
  }
  return "";
}

namespace {

// The part of the acceptance that does not depend on the start: enough points, enough
// inliers.
Refusal usability(const match::MatchResult& m, const TrackingParams& tp) {
  if (!m.ok()) return Refusal::kMatchFailed;
  if (m.points_used < static_cast<std::size_t>(std::max(tp.min_points, 0))) {
    return Refusal::kTooFewPoints;
  }
  if (!(m.inlier_fraction >= tp.min_inlier_fraction)) return Refusal::kFewInliers;
  return Refusal::kNone;
}

}  // namespace

Refusal Acceptance::refusal(const match::MatchResult& m, const Pose2D& start) const {
  const TrackingParams& tp = *params;
  if (const Refusal r = usability(m, tp); r != Refusal::kNone) return r;
  if (m.inlier_fraction >= tp.large_correction_min_inlier_fraction) return Refusal::kNone;
  // Written so that a non-finite correction is refused (fails closed).
  if (tp.max_correction_xy_m > 0 &&
      !(std::hypot(m.pose.x - start.x, m.pose.y - start.y) <= tp.max_correction_xy_m)) {
    return Refusal::kCorrectionXy;
  }
  if (tp.max_correction_theta_rad > 0 &&
      !(std::abs(wrapAngle(m.pose.theta - start.theta)) <= tp.max_correction_theta_rad)) {
    return Refusal::kCorrectionTheta;
  }
  return Refusal::kNone;
}

bool Acceptance::usable(const match::MatchResult& m) const {
  return usability(m, *params) == Refusal::kNone;
}

bool GapSearch::applies(bool has_increment, bool after_gap) const {
  return params->enabled && has_increment && after_gap &&
         (params->gap_search_xy_m > 0 || params->gap_search_theta_rad > 0);
}

std::optional<match::MatchResult> GapSearch::search(match::PerfectMatcher& matcher,
                                                    const field::DistanceField& field,
                                                    const PointCloud& points,
                                                    const Pose2D& prediction,
                                                    const match::MatchResult& own,
                                                    const Acceptance& acceptance) const {
  const double sxy = params->gap_search_xy_m, sth = params->gap_search_theta_rad;
  match::MatchResult best;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        if (i == 0 && j == 0 && k == 0) continue;  // the prediction: `own`
        const Pose2D start{prediction.x + i * sxy, prediction.y + j * sxy,
                           wrapAngle(prediction.theta + k * sth)};
        match::MatchResult m = matcher.match(field, points, start);
        if (acceptance.usable(m) && (!acceptance.usable(best) || m.cost < best.cost)) {
          best = std::move(m);
        }
      }
    }
  }
  if (acceptance.usable(best) &&
      (!acceptance.usable(own) || best.cost < params->recheck_cost_ratio * own.cost)) {
    return best;
  }
  return std::nullopt;
}

Eigen::Vector3d GapSearch::searchVariances() const {
  const double sxy = params->gap_search_xy_m, sth = params->gap_search_theta_rad;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth);
}

Doubt doubtIncrement(OdometryFault time_fault, const OdometryIncrement& inc, double dt,
                     const EkfState& prediction, const match::MatchResult& match,
                     bool match_usable, const OdometryCheckParams& p) {
  Doubt d;
  d.fault = time_fault;
  if (d.fault == OdometryFault::kTimeBackward) {
    d.why = "odometry stamped before the sample before it";
  } else if (d.fault == OdometryFault::kTimeRepeated) {
    d.why = "a new odometry pose with the previous sample's timestamp";
  } else {
    d.fault = checkIncrement(inc, dt, p, &d.why);
  }
  if (d.fault != OdometryFault::kNone || !match_usable) return d;
  d.m2 = mahalanobis2(prediction.pose, match.pose, prediction.covariance + match.covariance);
  if (d.m2 > p.gate_chi2) {
    d.fault = OdometryFault::kDisagrees;
    char buf[128];
    std::snprintf(buf, sizeof buf, "match and odometry prediction differ by chi2 %f (gate %g)",
                  d.m2, p.gate_chi2);
    d.why = buf;
  }
  return d;
}

bool Recheck::worthwhile(OdometryFault fault, const OdometryIncrement& inc) const {
  return fault != OdometryFault::kDisagrees || std::abs(inc.d) >= params->recheck_min_xy_m ||
         std::abs(inc.dtheta) >= params->recheck_min_theta_rad;
}

bool Recheck::better(OdometryFault fault, const match::MatchResult& alt, const Pose2D& prior,
                     const match::MatchResult& own, const Pose2D& prediction,
                     const Acceptance& acceptance) const {
  // Beyond the limits or out of order, the increment is suspect on its own and a lower
  // cost decides; a plausible increment the match merely disagrees with is replaced only
  // by a clearly better explanation.
  const double margin = fault == OdometryFault::kDisagrees ? params->recheck_cost_ratio : 1.0;
  return acceptance.accepts(alt, prior) &&
         (!acceptance.accepts(own, prediction) || alt.cost < margin * own.cost);
}

std::optional<match::MatchResult> OutlierTrim::rematch(match::PerfectMatcher& matcher,
                                                       const field::DistanceField& field,
                                                       const PointCloud& points,
                                                       const match::MatchResult& own,
                                                       const Pose2D& prediction,
                                                       const Acceptance& acceptance) const {
  // Off: with outlier_max_fraction = 0 no trimmed set is ever big enough to match.
  if (!(params->outlier_max_fraction > 0)) return std::nullopt;
  const DegradedMatch degraded{params};
  const std::size_t all = std::max<std::size_t>(own.points_used, 1);
  Pose2D at = prediction;
  for (int round = 0; round < 2; ++round) {
    const PointCloud kept = withoutShortOutliers(field, points, at, params->outlier_distance_m);
    const auto n_kept = static_cast<std::size_t>(kept.cols());
    if (n_kept < (1.0 - params->outlier_max_fraction) * static_cast<double>(all) ||
        n_kept >= all) {
      break;
    }
    match::MatchResult robust = matcher.match(field, kept, prediction);
    const bool clean_on_kept = robust.ok() && !degraded.applies(robust);
    robust.inlier_fraction *= static_cast<double>(n_kept) / static_cast<double>(all);
    robust.points_used = own.points_used;
    if (clean_on_kept && acceptance.accepts(robust, prediction)) return robust;
    if (!robust.ok()) break;
    at = robust.pose;
  }
  return std::nullopt;
}

PointCloud withoutShortOutliers(const field::DistanceField& field, const PointCloud& points,
                                const Pose2D& pose, double max_d_m) {
  const Eigen::Vector2d o = field.localOrigin();
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double res = field.resolution();
  const Eigen::Index n = points.cols();
  const auto toLocal = [&](double x, double y, float z, Eigen::Ref<Eigen::Vector3f> out) {
    out(0) = static_cast<float>(c * x - s * y + (pose.x - o.x()));
    out(1) = static_cast<float>(s * x + c * y + (pose.y - o.y()));
    out(2) = z;
  };
  Eigen::Matrix3Xf local(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    toLocal(points(0, i), points(1, i), points(2, i), local.col(i));
  }
  std::vector<field::Sample> d(static_cast<std::size_t>(n));
  field.sampleLocal(local, d.data());
  std::vector<Eigen::Index> keep;
  std::vector<field::Sample> beam;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!local.col(i).allFinite()) continue;
    if (d[static_cast<std::size_t>(i)].d < max_d_m) {
      keep.push_back(i);
      continue;
    }
    // Does the beam pass a wall before the point? Samples every cell along it, from
    // two cells off the robot to max_d_m short of the point.
    const double range = std::hypot(points(0, i), points(1, i));
    const double stop = range - max_d_m;
    const double first = 2.0 * res;
    if (!(res > 0) || stop <= first) continue;  // a short beam in free space: an outlier
    const auto steps = static_cast<Eigen::Index>(std::min((stop - first) / res, 1e5)) + 1;
    Eigen::Matrix3Xf along(3, steps);
    for (Eigen::Index k = 0; k < steps; ++k) {
      const double r = first + static_cast<double>(k) * res;
      toLocal(points(0, i) * r / range, points(1, i) * r / range, points(2, i), along.col(k));
    }
    beam.resize(static_cast<std::size_t>(steps));
    field.sampleLocal(along, beam.data());
    bool through_wall = false;
    for (const field::Sample& b : beam) through_wall = through_wall || b.d < res;
    if (through_wall) keep.push_back(i);
  }
  PointCloud out(3, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    out.col(static_cast<Eigen::Index>(k)) = points.col(keep[k]);
  }
  return out;
}

bool StallRule::applies(const OdometryIncrement& inc, const match::MatchResult& m,
                        const Pose2D& prior) const {
  const bool match_moved =
      std::hypot(m.pose.x - prior.x, m.pose.y - prior.y) >= params->stall_min_motion_xy_m ||
      std::abs(wrapAngle(m.pose.theta - prior.theta)) >= params->stall_min_motion_theta_rad;
  return isStill(inc, *params) && match_moved;
}

}  // namespace pm::track
