#include "pm/localize/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pm/global/rules.hpp"

namespace pm::localize {

const char* toString(LocalizerState s) {
  switch (s) {
    case LocalizerState::kInitialising: return "INITIALISING";
    case LocalizerState::kTracking: return "TRACKING";
    case LocalizerState::kLost: return "LOST";
  }
  return "UNKNOWN";
}

Localizer::Localizer(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
                     LocalizerParams params)
    : occupancy_(&occupancy),
      params_(params),
      tracker_(field, params.tracking),
      global_(field, params.global, params.tracking.match, params.tracking.odometry) {}

void Localizer::startTracking(const Pose2D& pose, bool use_compass) {
  use_compass_ = use_compass;
  tracker_.reset(pose);
  state_ = LocalizerState::kTracking;
  started_ = true;
  bad_since_.reset();
  inlier_filtered_ = 1.0;
  last_t_.reset();
  decided_at_.reset();
  last_good_pose_ = pose;
  odom_at_good_ = odom_latest_;
}

void Localizer::startGlobal(std::optional<Pose2D> seed, bool use_compass) {
  use_compass_ = use_compass;
  global_.start(*occupancy_, seed, use_compass);
  state_ = LocalizerState::kInitialising;
  started_ = true;
  bad_since_.reset();
}

void Localizer::addOdometry(double t, const Pose2D& odometry) {
  odom_latest_ = odometry;
  tracker_.addOdometry(t, odometry);
  global_.addOdometry(t, odometry);
}

void Localizer::addCompass(double t, double heading_rad) { global_.addCompass(t, heading_rad); }

LocalizerStep Localizer::addScan(double t, const PointCloud& points) {
  LocalizerStep out;
  out.t = t;
  if (!started_) startGlobal({}, use_compass_);

  if (state_ == LocalizerState::kTracking) {
    const track::StepResult r = tracker_.addScan(t, points);
    out.tracking = r;
    out.estimate = r.state;
    out.state = LocalizerState::kTracking;
    out.pose_valid = true;
    const double dt = last_t_ ? std::max(0.0, t - *last_t_) : 0.0;
    last_t_ = t;
    if (points.cols() == 0) return out;  // nothing seen, nothing learnt
    const double inliers = r.match.ok() ? r.match.inlier_fraction : 0.0;
    inlier_filtered_ += global::lowPassGain(dt, params_.lost.filter_tau_s) * (inliers - inlier_filtered_);
    if (inlier_filtered_ >= params_.lost.min_inlier_fraction) {
      bad_since_.reset();
      if (r.step_state == track::StepState::kTracking) {
        last_good_pose_ = r.state.pose;
        odom_at_good_ = odom_latest_;
      }
      return out;
    }
    if (!bad_since_) bad_since_ = t;
    if (!params_.lost.enabled || t - *bad_since_ < params_.lost.time_s) return out;
    // LOST: global localisation from scratch, with the last good pose carried forward by
    // the odometry since as one more hypothesis.
    std::optional<Pose2D> seed = last_good_pose_;
    if (seed && odom_at_good_ && odom_latest_) {
      seed = compose(*seed, between(*odom_at_good_, *odom_latest_));
    }
    const bool distrust =
        decided_with_compass_ && decided_at_ && t - *decided_at_ < params_.lost.compass_trust_s;
    std::ostringstream note;
    note.precision(3);
    note << "inlier fraction (filtered) " << inlier_filtered_ << " below "
         << params_.lost.min_inlier_fraction << " for " << (t - *bad_since_)
         << " s: lost; global localisation restarts"
         << (seed ? " seeded with the last good pose" : "");
    if (distrust && use_compass_) {
      note << ", without the compass (the decision made with it " << (t - *decided_at_)
           << " s ago did not hold)";
    }
    global_.start(*occupancy_, seed, use_compass_ && !distrust);
    ++restarts_;
    bad_since_.reset();
    state_ = LocalizerState::kInitialising;
    out.state = LocalizerState::kLost;
    out.pose_valid = false;
    out.note = note.str();
    return out;
  }

  // INITIALISING: one cycle of METHOD §4.
  global::GlobalCycle c = global_.addScan(t, points);
  out.state = LocalizerState::kInitialising;
  if (c.decision) {
    // METHOD §4.2.5: Position Tracking starts from the chosen hypothesis.
    track::EkfState s;
    s.pose = c.decision->pose;
    s.covariance = c.decision->covariance;
    tracker_.reset(s);
    state_ = LocalizerState::kTracking;
    last_good_pose_ = s.pose;
    odom_at_good_ = odom_latest_;
    inlier_filtered_ = c.decision->inlier_fraction;
    last_t_ = t;
    decided_at_ = t;
    decided_with_compass_ = c.with_compass;
    out.state = LocalizerState::kTracking;
    out.pose_valid = true;
    out.estimate = s;
    std::ostringstream note;
    note << "hypothesis " << c.decision->hypothesis_id << " chosen (score " << c.decision->score
         << ", " << c.decision->survivors << " survivors): tracking";
    out.note = note.str();
  } else if (c.restarted) {
    out.note = c.note;
  }
  out.global = std::move(c);
  return out;
}

}  // namespace pm::localize
