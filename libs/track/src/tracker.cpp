#include "pm/track/tracker.hpp"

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
    : field_(&field), params_(params), matcher_(params.match) {}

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

void Tracker::addOdometry(double /*t*/, const Pose2D& odometry) {
  odom_latest_ = odometry;
  if (!odom_last_step_) odom_last_step_ = odometry;
}

StepResult Tracker::addScan(double t, const PointCloud& points) {
  StepResult out;
  out.t = t;
  // METHOD §3 prediction.
  if (odom_latest_ && odom_last_step_) {
    track::predict(state_, track::incrementBetween(*odom_last_step_, *odom_latest_),
                   params_.odometry);
    odom_last_step_ = odom_latest_;
  } else {
    const double sxy = params_.tracking.no_odometry_sigma_xy_m;
    const double sth = params_.tracking.no_odometry_sigma_theta_rad;
    track::predictStatic(state_, Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal());
  }
  out.points = static_cast<std::size_t>(points.cols());
  out.match = matcher_.match(*field_, points, state_.pose);
  const TrackingParams& tp = params_.tracking;
  if (!out.match.ok()) {
    out.note = std::string("match failed: ") + out.match.reason;
  } else if (out.match.points_used < static_cast<std::size_t>(tp.min_points)) {
    out.note = "too few points";
  } else if (out.match.inlier_fraction < tp.min_inlier_fraction) {
    out.note = "inlier fraction below min_inlier_fraction";
  } else if (out.match.inlier_fraction < tp.large_correction_min_inlier_fraction &&
             tp.max_correction_xy_m > 0 &&
             std::hypot(out.match.pose.x - state_.pose.x, out.match.pose.y - state_.pose.y) >
                 tp.max_correction_xy_m) {
    out.note = "correction above max_correction_xy_m";
  } else if (out.match.inlier_fraction < tp.large_correction_min_inlier_fraction &&
             tp.max_correction_theta_rad > 0 &&
             std::abs(wrapAngle(out.match.pose.theta - state_.pose.theta)) >
                 tp.max_correction_theta_rad) {
    out.note = "correction above max_correction_theta_deg";
  } else {
    // METHOD §3 update with P_match of METHOD §2.
    track::update(state_, out.match.pose, out.match.covariance);
    out.step_state = StepState::kTracking;
  }
  out.state = state_;
  return out;
}

}  // namespace pm::track
