#include "pm/track/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pm::track {
namespace {

// The scan without its outliers (docs/odometry-faults.md, robust outlier handling) when
// the robot is at `pose`: a point farther than max_d_m from the map is dropped when it is
// short of the map, i.e. its beam from the robot reaches it without passing a mapped wall
// (the field along the beam never falls below one cell): phantom returns and people are
// such short ranges in free space. A far point beyond a wall is kept: it is evidence
// against the pose, not an outlier. Non-finite points are left out.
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

}  // namespace

const char* toString(StepState s) {
  switch (s) {
    case StepState::kTracking: return "TRACKING";
    case StepState::kPredictOnly: return "PREDICT_ONLY";
  }
  return "UNKNOWN";
}

Tracker::Tracker(const field::DistanceField& field, TrackerParams params)
    : field_(&field), params_(params), matcher_([&] {
        match::MatchParams m = params.match;
        if (params.tracking.match_lc_m > 0) m.lc_m = params.tracking.match_lc_m;
        return m;
      }()) {}

void Tracker::reset(const Pose2D& pose) {
  EkfState s;
  s.pose = pose;
  const double sxy = params_.tracking.init_sigma_xy_m;
  const double sth = params_.tracking.init_sigma_theta_rad;
  s.covariance = Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
  reset(s);
}

void Tracker::reset(const EkfState& state) {
  state_ = state;
  odom_last_step_ = odom_latest_;
}

void Tracker::addOdometry(double t, const Pose2D& odometry) {
  // Cumulative poses: a sample out of time order still carries the motion up to it, so
  // it is kept, but the step it feeds is checked against the scan (odometry-faults.md).
  if (odom_latest_t_ && t < *odom_latest_t_) {
    odom_time_fault_ = OdometryFault::kTimeBackward;
  } else if (odom_latest_t_ && t == *odom_latest_t_ && odom_latest_ &&
             !(odometry.x == odom_latest_->x && odometry.y == odom_latest_->y &&
               odometry.theta == odom_latest_->theta)) {
    odom_time_fault_ = OdometryFault::kTimeRepeated;
  }
  odom_latest_t_ = t;
  odom_latest_ = odometry;
  if (!odom_last_step_) odom_last_step_ = odometry;
}

bool Tracker::acceptable(const match::MatchResult& m, const Pose2D& start) const {
  const TrackingParams& tp = params_.tracking;
  if (!usable(m)) return false;
  if (m.inlier_fraction >= tp.large_correction_min_inlier_fraction) return true;
  return (tp.max_correction_xy_m <= 0 ||
          std::hypot(m.pose.x - start.x, m.pose.y - start.y) <= tp.max_correction_xy_m) &&
         (tp.max_correction_theta_rad <= 0 ||
          std::abs(wrapAngle(m.pose.theta - start.theta)) <= tp.max_correction_theta_rad);
}

bool Tracker::usable(const match::MatchResult& m) const {
  const TrackingParams& tp = params_.tracking;
  return m.ok() && m.points_used >= static_cast<std::size_t>(std::max(tp.min_points, 0)) &&
         m.inlier_fraction >= tp.min_inlier_fraction;
}

bool Tracker::degraded(const match::MatchResult& m) const {
  const OdometryCheckParams& oc = params_.odometry_check;
  if (m.inlier_fraction < oc.degraded_inlier_fraction) return true;
  return oc.degraded_cost_ratio > 0 && typical_cost_per_point_ && m.points_used > 0 &&
         m.cost / static_cast<double>(m.points_used) >
             oc.degraded_cost_ratio * *typical_cost_per_point_;
}

StepResult Tracker::addScan(double t, const PointCloud& points) {
  StepResult out;
  out.t = t;
  const double dt = last_scan_t_ ? t - *last_scan_t_ : std::nan("");
  last_scan_t_ = t;
  const OdometryCheckParams& oc = params_.odometry_check;
  // A gap: far longer than the typical scan interval (dropped scans, a blocked driver).
  // Intervals shorter than min_step_dt_s are timestamp jitter (a logger that stamps
  // scans in bunches, as Intel's does) and count as that long, as in rule 2.
  const double dt_step = std::isfinite(dt) ? std::max(dt, oc.min_step_dt_s) : dt;
  const bool after_gap =
      std::isfinite(dt_step) && typical_dt_ && dt_step > oc.gap_factor * *typical_dt_;
  if (std::isfinite(dt_step) && !after_gap) {
    typical_dt_ = typical_dt_ ? *typical_dt_ + 0.05 * (dt_step - *typical_dt_) : dt_step;
  }
  const EkfState prior = state_;  // the last corrected pose
  std::optional<OdometryIncrement> inc;
  // METHOD §3 prediction.
  if (odom_latest_ && odom_last_step_) {
    inc = incrementBetween(*odom_last_step_, *odom_latest_, params_.odometry.omnidirectional);
    predict(state_, *inc, params_.odometry);
    odom_last_step_ = odom_latest_;
  } else {
    const double sxy = params_.tracking.no_odometry_sigma_xy_m;
    const double sth = params_.tracking.no_odometry_sigma_theta_rad;
    predictStatic(state_, Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal());
  }
  out.points = static_cast<std::size_t>(points.cols());
  out.match = matcher_.match(*field_, points, state_.pose);
  bool gap_searched = false;
  if (oc.enabled && inc && after_gap && (oc.gap_search_xy_m > 0 || oc.gap_search_theta_rad > 0)) {
    // After a gap: the odometry of the whole gap is in the prediction. The scan is
    // matched from a grid of starts spanning the search region around it; the lowest
    // cost wins when it is clearly lower than the prediction's own match (below
    // recheck_cost_ratio of it: two runs into the same minimum differ by a few per
    // cent, and where the map is poor neighbouring minima cost about the same). Then
    // the prediction's covariance grows by the search region, so the update follows it
    // (docs/odometry-faults.md).
    const double sxy = oc.gap_search_xy_m, sth = oc.gap_search_theta_rad;
    match::MatchResult best;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          const Pose2D start{state_.pose.x + i * sxy, state_.pose.y + j * sxy,
                             wrapAngle(state_.pose.theta + k * sth)};
          match::MatchResult m = matcher_.match(*field_, points, start);
          if (usable(m) && (!usable(best) || m.cost < best.cost)) best = std::move(m);
        }
      }
    }
    if (usable(best) &&
        (!usable(out.match) || best.cost < oc.recheck_cost_ratio * out.match.cost)) {
      out.match = std::move(best);
      state_.covariance += Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
      gap_searched = true;
    }
  }
  if (oc.enabled && inc) {
    // docs/odometry-faults.md: doubt the increment when its timestamps are out of order,
    // when it is beyond the robot's limits, or when the match lands outside the gate the
    // prediction and the match covariances allow.
    std::string why;
    OdometryFault fault = odom_time_fault_;
    if (fault != OdometryFault::kNone) {
      why = std::string("odometry timestamp ") + toString(fault);
    } else {
      fault = checkIncrement(*inc, dt, oc, &why);
    }
    double m2 = 0.0;
    if (fault == OdometryFault::kNone && usable(out.match)) {
      m2 = mahalanobis2(state_.pose, out.match.pose,
                               state_.covariance + out.match.covariance);
      if (m2 > oc.gate_chi2) {
        fault = OdometryFault::kDisagrees;
        why = "match outside the prediction's gate (chi2 " + std::to_string(m2) + ")";
      }
    }
    if (fault != OdometryFault::kNone) {
      // Match also from the last corrected pose without the increment and keep the
      // better explained solution (lower cost on the same points; the odometry's own
      // wins a near tie). Then raise the process noise of this step: without the
      // increment, to what the robot's limits allow in dt; with an increment the match
      // only disagrees with, by the factor that brings the disagreement back to the
      // gate (the least inflation that explains it).
      const bool recheck = fault != OdometryFault::kDisagrees ||
                           std::abs(inc->d) >= oc.recheck_min_xy_m ||
                           std::abs(inc->dtheta) >= oc.recheck_min_theta_rad;
      match::MatchResult alt;
      if (recheck) alt = matcher_.match(*field_, points, prior.pose);
      // Beyond the limits or out of order, the increment is suspect on its own and a
      // lower cost decides; a plausible increment the match merely disagrees with is
      // replaced only by a clearly better explanation (the costs of two RPROP runs into
      // the same minimum differ by a few per cent).
      const double margin = fault == OdometryFault::kDisagrees ? oc.recheck_cost_ratio : 1.0;
      // A solution the acceptance rules below would reject (too far from its start)
      // explains nothing: the other one wins if it passes them.
      const bool alt_better =
          recheck && acceptable(alt, prior.pose) &&
          (!acceptable(out.match, state_.pose) || alt.cost < margin * out.match.cost);
      const bool match_moved =
          std::hypot(out.match.pose.x - prior.pose.x, out.match.pose.y - prior.pose.y) >=
              oc.stall_min_motion_xy_m ||
          std::abs(wrapAngle(out.match.pose.theta - prior.pose.theta)) >=
              oc.stall_min_motion_theta_rad;
      if (alt_better) {
        out.match = alt;
        out.odometry_distrusted = true;
        if (fault == OdometryFault::kDisagrees) {
          state_.pose = prior.pose;  // the increment's direction is wrong, its size is not
        } else {
          state_ = prior;
          state_.covariance += distrustedProcessNoise(dt, oc);
        }
      } else if (fault == OdometryFault::kTooFast) {
        state_.covariance += distrustedProcessNoise(dt, oc);
      } else if (fault == OdometryFault::kDisagrees && degraded(out.match)) {
        // The match disagrees and is itself degraded (few inliers, or a cost per point
        // far above the recent good matches': phantom returns, people in front of the
        // laser, a part of the world the map lacks). Checked before the stall rule: a
        // degraded match is no evidence that the robot moved. First the outliers go:
        // matched again from the prediction without the points far from the map there;
        // if that match is sound it is used. Otherwise the match's covariance is
        // widened until the disagreement lies on the gate, so the odometry carries this
        // step.
        fault = OdometryFault::kMatchDegraded;
        // Two rounds, as a trimmed estimator does: the points near the map at the
        // prediction, matched; then the points near the map at that match, matched.
        const std::size_t all = std::max<std::size_t>(out.match.points_used, 1);
        match::MatchResult robust;
        bool robust_sound = false;
        Pose2D at = state_.pose;
        for (int round = 0; round < 2; ++round) {
          const PointCloud kept = withoutShortOutliers(*field_, points, at, oc.outlier_distance_m);
          const auto n_kept = static_cast<std::size_t>(kept.cols());
          if (n_kept < (1.0 - oc.outlier_max_fraction) * static_cast<double>(all) ||
              n_kept >= all) {
            break;
          }
          robust = matcher_.match(*field_, kept, state_.pose);
          // Sound: not degraded on its own points (their inliers and cost) and within the
          // correction limits of the prediction. Its inlier fraction then counts every
          // point of the scan (the dropped ones are outliers: the LOST rules must still
          // see a scan that fits poorly).
          // Not the gate: with the filter's overconfidence (docs/accuracy.md, NEES) a
          // sound match is outside it on half of the clean steps.
          const bool clean_on_kept = robust.ok() && !degraded(robust);
          robust.inlier_fraction *= static_cast<double>(n_kept) / static_cast<double>(all);
          robust.points_used = out.match.points_used;
          robust_sound = clean_on_kept && acceptable(robust, state_.pose);
          if (robust_sound || !robust.ok()) break;
          at = robust.pose;
        }
        if (robust_sound) {
          out.match = robust;
          fault = OdometryFault::kOutliersRemoved;
        } else {
          out.match.covariance = widenedToGate(out.match.covariance, state_.covariance, m2,
                                               oc.gate_chi2);
        }
      } else if (fault == OdometryFault::kDisagrees && isStill(*inc, oc) &&
                 match_moved) {
        // A stall: the odometry says "no motion" while the scan moved beyond the gate.
        // For this step there is no odometry: the matcher decides, as in a log
        // without odometry ([tracking] no_odometry_sigma_*).
        fault = OdometryFault::kStall;
        const double sxy = params_.tracking.no_odometry_sigma_xy_m;
        const double sth = params_.tracking.no_odometry_sigma_theta_rad;
        state_.covariance += Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
      }
      // Otherwise (a disagreement the odometry's own match explains as well, timestamps
      // out of order) the step goes on as METHOD §3 says: which of the two is wrong
      // cannot be told from one step.
      out.odometry_fault = fault;
      out.note = why + (alt_better ? ": matched from the last corrected pose instead"
                        : fault == OdometryFault::kStall
                            ? ": odometry still while the scan moves (stall), matcher alone"
                        : fault == OdometryFault::kMatchDegraded
                            ? ": the match is degraded (few inliers or a high cost), its "
                              "covariance widened"
                        : fault == OdometryFault::kOutliersRemoved
                            ? ": the match is degraded, matched again without the points far "
                              "from the map"
                            : ": odometry kept");
    }
  }
  if (gap_searched) {
    out.note = (out.note.empty() ? std::string() : out.note + "; ") +
               "after a gap in the scans: the match from the search around the prediction";
  }
  odom_time_fault_ = OdometryFault::kNone;
  const TrackingParams& tp = params_.tracking;
  const std::string doubt = out.note.empty() ? "" : out.note + "; ";
  if (!out.match.ok()) {
    out.note = doubt + "match failed: " + out.match.reason;
  } else if (out.match.points_used < static_cast<std::size_t>(tp.min_points)) {
    out.note = doubt + "too few points";
  } else if (out.match.inlier_fraction < tp.min_inlier_fraction) {
    out.note = doubt + "inlier fraction below min_inlier_fraction";
  } else if (out.match.inlier_fraction < tp.large_correction_min_inlier_fraction &&
             tp.max_correction_xy_m > 0 &&
             std::hypot(out.match.pose.x - state_.pose.x, out.match.pose.y - state_.pose.y) >
                 tp.max_correction_xy_m) {
    out.note = doubt + "correction above max_correction_xy_m";
  } else if (out.match.inlier_fraction < tp.large_correction_min_inlier_fraction &&
             tp.max_correction_theta_rad > 0 &&
             std::abs(wrapAngle(out.match.pose.theta - state_.pose.theta)) >
                 tp.max_correction_theta_rad) {
    out.note = doubt + "correction above max_correction_theta_deg";
  } else {
    // METHOD §3 update with P_match of METHOD §2.
    update(state_, out.match.pose, out.match.covariance);
    out.step_state = StepState::kTracking;
  }
  if (out.step_state != StepState::kTracking &&
      out.odometry_fault == OdometryFault::kTooFast && !out.odometry_distrusted) {
    // No match to vouch for it: an increment the robot cannot have made is not applied
    // blindly (a jump that never happened would stay in the estimate for good).
    state_ = prior;
    state_.covariance += distrustedProcessNoise(dt, oc);
    out.note += "; the increment beyond the robot's limits is not applied";
  }
  if (out.step_state == StepState::kTracking && out.match.points_used > 0 &&
      out.odometry_fault != OdometryFault::kMatchDegraded &&
      out.odometry_fault != OdometryFault::kOutliersRemoved) {
    // The typical cost per point of good matches, low-passed over typical_cost_tau_s.
    const double c = out.match.cost / static_cast<double>(out.match.points_used);
    const double step = std::isfinite(dt) ? std::clamp(dt, 0.0, oc.typical_cost_tau_s) : 0.0;
    const double gain = 1.0 - std::exp(-std::max(step, oc.min_step_dt_s) / oc.typical_cost_tau_s);
    typical_cost_per_point_ = typical_cost_per_point_
                                  ? *typical_cost_per_point_ + gain * (c - *typical_cost_per_point_)
                                  : c;
  }
  out.state = state_;
  return out;
}

}  // namespace pm::track
