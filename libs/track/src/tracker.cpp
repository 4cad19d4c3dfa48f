#include "pm/track/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace pm::track {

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

StepResult Tracker::addScan(double t, const PointCloud& points) {
  StepResult out;
  out.t = t;
  const double dt = last_scan_t_ ? t - *last_scan_t_ : std::nan("");
  last_scan_t_ = t;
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
  const OdometryCheckParams& oc = params_.odometry_check;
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
      else if (fault == OdometryFault::kDisagrees &&
               out.match.inlier_fraction < oc.degraded_inlier_fraction) {
        // The match disagrees and is itself degraded (people in front of the laser, a
        // part of the world the map lacks): its covariance is widened by the factor that
        // explains the disagreement, so the odometry carries this step.
        out.match.covariance *= m2 / oc.gate_chi2;
        fault = OdometryFault::kMatchDegraded;
      }
      // Otherwise (a disagreement the odometry's own match explains as well, timestamps
      // out of order) the step goes on as METHOD §3 says: which of the two is wrong
      // cannot be told from one step.
      out.odometry_fault = fault;
      out.note = why + (alt_better ? ": matched from the last corrected pose instead"
                        : fault == OdometryFault::kStall
                            ? ": odometry still while the scan moves (stall), matcher alone"
                        : fault == OdometryFault::kMatchDegraded
                            ? ": the match is degraded (few inliers), its covariance widened"
                            : ": odometry kept");
    }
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
  out.state = state_;
  return out;
}

}  // namespace pm::track
