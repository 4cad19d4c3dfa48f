#include "pm/robot/robot_core.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "pm/common/params.hpp"

namespace pm::robot {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

void checkPose(const Pose2D& p, const std::optional<Eigen::Matrix3d>& cov) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    throw std::invalid_argument("the pose is not finite");
  }
  if (!cov) return;
  const Eigen::Matrix3d& c = *cov;
  if (!c.allFinite() || !c.isApprox(c.transpose(), 1e-9)) {
    throw std::invalid_argument("the covariance is not finite and symmetric");
  }
  // Positive definite: a Cholesky factorisation exists.
  if (Eigen::LLT<Eigen::Matrix3d>(c).info() != Eigen::Success) {
    throw std::invalid_argument("the covariance is not positive definite");
  }
}

}  // namespace

void HealthParams::validate() const {
  checkRange("laser_timeout_s", laser_timeout_s, 0.01, 3600.0);
  checkRange("laser_lost_s", laser_lost_s, 0.01, 3600.0);
  checkThat(laser_lost_s > laser_timeout_s, "laser_lost_s", "a value above laser_timeout_s");
}

RobotCore::RobotCore(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
                     CoreParams params, StartPose start, bool use_compass)
    : params_(params),
      start_(std::move(start)),
      use_compass_(use_compass),
      localizer_(std::make_unique<localize::Localizer>(field, occupancy, params.localizer)) {
  inSection("health", [&] { params_.health.validate(); });
  inSection("exploration", [&] { params_.exploration.validate(); });
  if (start_.kind == StartPose::Kind::kPose) checkPose(start_.pose, start_.covariance);
  last_step_msg_.reason = "waiting for the first laser scan";
}

void RobotCore::addOdometry(double t, const Pose2D& odometry) {
  localizer_->addOdometry(t, odometry);
  odom_latest_ = odometry;
  last_odom_t_ = t;
}

void RobotCore::addCompass(double t, double heading_rad) {
  if (use_compass_) localizer_->addCompass(t, heading_rad);
}

void RobotCore::startIfNeeded() {
  if (started_) return;
  // Started at the first step, after the odometry before it, as pm-localize does.
  started_ = true;
  if (start_.kind == StartPose::Kind::kPose) {
    trackFrom(start_.pose, start_.covariance);
    fit_check_pending_ = start_.check_fit;
  } else {
    localizer_->startGlobal({}, use_compass_);
  }
}

// Without a covariance the Localizer's start pose ([tracking] init_sigma_*).
void RobotCore::trackFrom(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance) {
  if (covariance) {
    localizer_->startTracking(pose, *covariance, use_compass_);
  } else {
    localizer_->startTracking(pose, use_compass_);
  }
}

// After a command the status messages tell the new belief (not the last step's), at the
// time of the last odometry, from which the next odometry moves it on.
void RobotCore::noteCommand(const std::string& reason) {
  PoseMessage& m = last_step_msg_;
  m.predicted = false;
  m.command_valid = false;
  m.pose_valid = localizer_->state() == localize::LocalizerState::kTracking;
  m.state = m.pose_valid ? RobotState::kTracking : RobotState::kInitialising;
  if (m.pose_valid) {
    const track::EkfState& s = localizer_->tracker().state();
    m.pose = s.pose;
    m.covariance = s.covariance;
    if (last_odom_t_) m.pose_t_s = *last_odom_t_;
    last_estimate_ = s;  // the pose saved ([last_pose]) is the commanded one
    last_estimate_t_ = m.pose_t_s;
  }
  m.reason = reason;
  odom_at_step_ = odom_latest_;
}

void RobotCore::setPose(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance) {
  checkPose(pose, covariance);
  started_ = true;
  fit_check_pending_ = false;  // a pose given now is believed, not checked
  trackFrom(pose, covariance);
  noteCommand("pose set by command");
}

void RobotCore::relocalise(std::optional<Pose2D> seed) {
  if (seed) checkPose(*seed, std::nullopt);
  started_ = true;
  fit_check_pending_ = false;
  localizer_->startGlobal(seed, use_compass_);
  noteCommand(seed ? "global localisation by command, seeded" : "global localisation by command");
}

void RobotCore::switchMap(const field::DistanceField& field,
                          const field::OccupancyGrid2D& occupancy, std::optional<Pose2D> pose,
                          const std::optional<Eigen::Matrix3d>& covariance) {
  if (pose) checkPose(*pose, covariance);
  auto next = std::make_unique<localize::Localizer>(field, occupancy, params_.localizer);
  // The odometry received last is the new Localizer's reference for the next increment.
  if (odom_latest_ && last_odom_t_) next->addOdometry(*last_odom_t_, *odom_latest_);
  localizer_ = std::move(next);
  started_ = true;
  fit_check_pending_ = false;
  if (pose) {
    trackFrom(*pose, covariance);
  } else {
    localizer_->startGlobal({}, use_compass_);
  }
  noteCommand(pose ? "map switched by command, tracking from the pose given"
                   : "map switched by command, global localisation");
}

PoseMessage RobotCore::addPoints(double t, const PointCloud& points) {
  startIfNeeded();
  const localize::LocalizerStep st = localizer_->addScan(t, points);
  ++steps_;
  last_scan_t_ = t;
  odom_at_step_ = odom_latest_;
  if (st.pose_valid) {
    last_estimate_ = st.estimate;
    last_estimate_t_ = t;
  }
  PoseMessage m = fromStep(st, points);
  m.stamp_s = t;
  m.pose_t_s = t;
  if (fit_check_pending_ && st.tracking) checkRestoredFit(m);
  last_step_msg_ = m;
  return m;
}

// StartPose::check_fit: the first tracking step from a restored pose decides whether it is
// believed. A poor fit restarts Initial Position Computation around the restored pose
// (the Localizer's seed), and this step publishes no pose.
void RobotCore::checkRestoredFit(PoseMessage& m) {
  fit_check_pending_ = false;
  const double f = localizer_->lastFit();
  const double limit = params_.localizer.lost.min_inlier_fraction;
  char buf[160];
  if (f >= limit) return;
  std::snprintf(buf, sizeof buf,
                "the restored pose fits the scan poorly (%.2f of the scan on the map, below %.2f): "
                "global localisation seeded with it",
                f, limit);
  localizer_->startGlobal(start_.pose, use_compass_);
  m.state = RobotState::kInitialising;
  m.pose_valid = false;
  m.predicted = false;
  m.reason = buf;
}

PoseMessage RobotCore::fromStep(const localize::LocalizerStep& st, const PointCloud& points) const {
  PoseMessage m;
  switch (st.state) {
    case localize::LocalizerState::kInitialising: m.state = RobotState::kInitialising; break;
    case localize::LocalizerState::kLost: m.state = RobotState::kLost; break;
    case localize::LocalizerState::kTracking:
      m.state = st.tracking && st.tracking->step_state != track::StepState::kTracking
                    ? RobotState::kPredictOnly
                    : RobotState::kTracking;
      break;
  }
  m.pose_valid = st.pose_valid;
  if (st.pose_valid) {
    m.pose = st.estimate.pose;
    m.covariance = st.estimate.covariance;
  }
  // "No compass" is what global localisation runs with: none configured, or none received
  // within [global] compass_wait_s.
  const bool without_compass = !use_compass_ || (st.global && !st.global->with_compass);
  std::string reason = st.note;
  if (st.tracking && !st.tracking->note.empty()) {
    reason += (reason.empty() ? "" : "; ") + st.tracking->note;
  }
  if (reason.empty()) {
    switch (m.state) {
      case RobotState::kInitialising:
        reason = std::string("global localisation") + (without_compass ? " without compass" : "");
        if (st.global) reason += ", " + std::to_string(st.global->live) + " hypotheses";
        break;
      case RobotState::kTracking: reason = "scan matched"; break;
      case RobotState::kPredictOnly: reason = "match not used"; break;
      case RobotState::kLost: reason = "match bad for too long"; break;
    }
  }
  m.reason = reason;
  // METHOD §4: without a compass the robot explores while the hypotheses converge.
  if (m.state == RobotState::kInitialising && without_compass && params_.exploration.enabled) {
    const VelocityCommand c = explorationCommand(points, params_.exploration);
    m.command_valid = true;
    m.command_v_mps = c.v_mps;
    m.command_w_radps = c.w_rad_s;
    m.reason += c.turning ? "; exploring: obstacle ahead, turning" : "; exploring: forward";
  }
  return m;
}

PoseMessage RobotCore::status(double now_s) const {
  PoseMessage m = last_step_msg_;
  m.stamp_s = now_s;
  if (!last_scan_t_) {
    m.state = RobotState::kInitialising;
    m.pose_valid = false;
    m.reason = "waiting for the first laser scan";
    return m;
  }
  const double silent = now_s - *last_scan_t_;
  if (silent >= params_.health.laser_lost_s) {
    m.state = RobotState::kLost;
    m.pose_valid = false;
    m.predicted = false;
    m.command_valid = false;
    m.reason = "laser silent for " + seconds(silent) + " (LOST after " +
               seconds(params_.health.laser_lost_s) + ")";
    return m;
  }
  // Between scans, or with the laser silent: the last estimate moved on by the odometry
  // that came since, marked as predicted with the odometry's time.
  if (m.pose_valid && odom_latest_ && odom_at_step_ && last_odom_t_ && *last_odom_t_ > *last_scan_t_) {
    m.pose = compose(m.pose, between(*odom_at_step_, *odom_latest_));
    m.pose_t_s = *last_odom_t_;
    m.predicted = true;
  }
  if (silent >= params_.health.laser_timeout_s) {
    m.command_valid = false;
    if (m.state == RobotState::kTracking || m.state == RobotState::kPredictOnly) {
      m.state = RobotState::kPredictOnly;
    }
    m.reason = "no laser scan for " + seconds(silent);
  }
  return m;
}

}  // namespace pm::robot
