#include "pm/localize/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "pm/common/params.hpp"
#include "pm/global/rules.hpp"

namespace pm::localize {

void LostParams::validate() const {
  checkRange("min_inlier_fraction", min_inlier_fraction, 0.0, 1.0);
  checkRange("filter_tau_s", filter_tau_s, 0.0, 3600.0);
  checkRange("time_s", time_s, 0.0, 3600.0);
  checkRange("evidence_inlier_fraction", evidence_inlier_fraction, 0.0, 1.0);
  checkRange("evidence_limit", evidence_limit, 0.0, 3600.0);
  checkRange("evidence_max_step_s", evidence_max_step_s, 0.001, 3600.0);
  checkRange("evidence_min_scans", evidence_min_scans, 1, 1000000);
  checkRange("compass_trust_s", compass_trust_s, 0.0, 1000000.0);
}

void LocalizerParams::validate() const {
  tracking.validate();  // names its sections itself
  inSection("global", [&] { global.validate(); });
  inSection("lost", [&] { lost.validate(); });
  inSection("background", [&] {
    background.validate();
    // The overrides must leave [global]'s rules valid (e.g. under its max_points_per_hypothesis).
    searchGlobalParams(global, background).validate();
  });
}

const char* toString(LocalizerState s) {
  switch (s) {
    case LocalizerState::kInitialising: return "INITIALISING";
    case LocalizerState::kTracking: return "TRACKING";
    case LocalizerState::kLost: return "LOST";
  }
  return "UNKNOWN";
}

namespace {

LocalizerParams validated(LocalizerParams p) {
  p.validate();
  return p;
}

}  // namespace

Localizer::Localizer(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
                     LocalizerParams params)
    : field_(&field),
      occupancy_(&occupancy),
      params_(validated(std::move(params))),
      checker_(params_.tracking.match),
      tracker_(field, params_.tracking),
      global_(field, params_.global, params_.tracking.match, params_.tracking.odometry),
      search_(field, occupancy, params_.background, params_.global, params_.tracking.match,
              params_.tracking.odometry) {}

void Localizer::startTracking(const Pose2D& pose, bool use_compass) {
  use_compass_ = use_compass;
  tracker_.reset(pose);
  state_ = LocalizerState::kTracking;
  started_ = true;
  window_.reset(1.0);
  evidence_.reset();
  last_t_.reset();
  compass_trust_.reset();
  good_pose_.set(pose, odom_latest_);
  search_.stop();
}

void Localizer::startTracking(const Pose2D& pose, const Eigen::Matrix3d& covariance,
                              bool use_compass) {
  startTracking(pose, use_compass);
  track::EkfState state;
  state.pose = pose;
  state.covariance = covariance;
  tracker_.reset(state);
}

void Localizer::startGlobal(std::optional<Pose2D> seed, bool use_compass) {
  use_compass_ = use_compass;
  global_.start(*occupancy_, seed, use_compass);
  state_ = LocalizerState::kInitialising;
  started_ = true;
  window_.clearBadRun();
  search_.stop();
}

void Localizer::addOdometry(double t, const Pose2D& odometry) {
  odom_latest_ = odometry;
  tracker_.addOdometry(t, odometry);
  global_.addOdometry(t, odometry);
  search_.addOdometry(t, odometry);
}

void Localizer::addCompass(double t, double heading_rad) {
  global_.addCompass(t, heading_rad);
  search_.addCompass(t, heading_rad);
}

LocalizerStep Localizer::addScan(double t, const PointCloud& points) {
  if (!started_) startGlobal({}, use_compass_);
  return state_ == LocalizerState::kTracking ? trackingStep(t, points)
                                             : initialisingStep(t, points);
}

// One tracker step, then the LOST rules ([lost]): the window rule on the filtered inlier
// fraction and the fast rule on the fit at the estimate. A step that keeps both quiet, and
// whose match was used with no evidence pending, is the new good pose. Then the background
// search ([background]), which may find the robot elsewhere.
LocalizerStep Localizer::trackingStep(double t, const PointCloud& points) {
  LocalizerStep out;
  out.t = t;
  const track::StepResult r = tracker_.addScan(t, points);
  out.tracking = r;
  out.estimate = r.state;
  out.state = LocalizerState::kTracking;
  out.pose_valid = true;
  const double dt = last_t_ ? std::max(0.0, t - *last_t_) : 0.0;
  last_t_ = t;
  if (points.cols() == 0) return out;  // nothing seen, nothing learnt
  const LostParams& lp = params_.lost;
  window_.add(t, dt, r.match.ok() ? r.match.inlier_fraction : 0.0, lp);
  InliersAtEstimate at_estimate(checker_, *field_, points, r);
  const bool evidence_lost = weighEvidence(at_estimate, r, dt);
  if (window_.good(lp) && !evidence_lost) {
    if (r.step_state == track::StepState::kTracking && evidence_.sum() == 0.0) {
      good_pose_.set(r.state.pose, odom_latest_);
    }
  } else if (const bool window_lost = window_.lost(t, lp);
             lp.enabled && (window_lost || evidence_lost)) {
    lose(t, window_lost, out);
    return out;
  }
  if (!lp.enabled) return out;  // the search's verdict is a LOST step
  const BackgroundVerdict v =
      search_.step(t, points, r.state.pose, at_estimate.scanFit(), compassAt(t));
  if (v.kidnap) kidnapped(t, v, out);
  return out;
}

bool Localizer::compassAt(double t) const {
  return use_compass_ && !compass_trust_.distrusted(t, params_.lost);
}

bool Localizer::weighEvidence(InliersAtEstimate& at_estimate, const track::StepResult& r,
                              double dt) {
  const LostParams& lp = params_.lost;
  // A scan with fewer points than the tracker matches says nothing about the pose.
  const int min_points = std::max(params_.tracking.tracking.min_points, 1);
  const bool informative = r.match.points_used >= static_cast<std::size_t>(min_points);
  if (!(lp.evidence_limit > 0) || !informative) return false;
  last_fit_ = at_estimate.fastRuleFit();
  return evidence_.add(last_fit_, dt, r.step_state == track::StepState::kTracking, lp);
}

void Localizer::lose(double t, bool window_lost, LocalizerStep& out) {
  const LostParams& lp = params_.lost;
  const std::optional<Pose2D> seed = good_pose_.carriedTo(odom_latest_);
  const bool distrust = compass_trust_.distrusted(t, lp);
  std::ostringstream note;
  note.precision(3);
  if (window_lost) {
    note << "inlier fraction (filtered) " << window_.filtered() << " below "
         << lp.min_inlier_fraction << " for " << (t - *window_.badSince()) << " s";
  } else {
    note << "the scan fits the map poorly at the match and at the estimate (evidence "
         << evidence_.sum() << " above " << lp.evidence_limit << ")";
  }
  note << ": lost; global localisation restarts"
       << (seed ? " seeded with the last good pose" : "");
  if (distrust && use_compass_) {
    note << ", without the compass (the decision made with it " << compass_trust_.since(t)
         << " s ago did not hold)";
  }
  restartGlobal(seed, use_compass_ && !distrust);
  leaveTracking(out);
  out.note = note.str();
}

// The grid is the map's and the same at every restart: laid again without walking the map
// (2.5 s on a 1 km² site), as start() would lay it (GlobalLocalizer::startAgain).
void Localizer::restartGlobal(std::optional<Pose2D> seed, bool use_compass) {
  if (global_.started()) {
    global_.startAgain(seed, use_compass);
  } else {
    global_.start(*occupancy_, seed, use_compass);
  }
}

void Localizer::leaveTracking(LocalizerStep& out) {
  search_.stop();
  ++restarts_;
  window_.clearBadRun();
  evidence_.reset();
  state_ = LocalizerState::kInitialising;
  out.state = LocalizerState::kLost;
  out.pose_valid = false;
}

void Localizer::kidnapped(double t, const BackgroundVerdict& v, LocalizerStep& out) {
  std::ostringstream note;
  note.precision(3);
  note << "the background search found a place " << v.candidate.x << " " << v.candidate.y
       << " that explains " << v.candidate_fit << " of the scan, the tracked pose "
       << v.tracked_fit << ": lost";
  if (use_compass_ && !search_.withCompass()) {
    note << " (searched without the compass: the decision made with it "
         << compass_trust_.since(t) << " s ago did not hold)";
  }
  ++kidnaps_;
  if (v.decision) {
    leaveTracking(out);
    LocalizerStep resumed;
    beginTracking(t, *v.decision, compassAt(t), resumed);
    note << "; " << resumed.note;
  } else {
    // A fresh start seeded with the place found: carrying on with the search's own
    // hypotheses recovered 0.3-1.6 s sooner on the Radish splices but once chose a wrong
    // place late, among three survivors (docs/global-localisation.md).
    restartGlobal(v.candidate, compassAt(t));
    leaveTracking(out);
    note << "; global localisation restarts seeded with the place found";
  }
  out.note = note.str();
}

// INITIALISING: one cycle of METHOD §4.
LocalizerStep Localizer::initialisingStep(double t, const PointCloud& points) {
  LocalizerStep out;
  out.t = t;
  global::GlobalCycle c = global_.addScan(t, points);
  out.state = LocalizerState::kInitialising;
  if (c.decision) {
    beginTracking(t, *c.decision, c.with_compass, out);
  } else if (c.restarted) {
    out.note = c.note;
  }
  out.global = std::move(c);
  return out;
}

void Localizer::beginTracking(double t, const global::GlobalDecision& d, bool with_compass,
                              LocalizerStep& out) {
  track::EkfState s;
  s.pose = d.pose;
  s.covariance = d.covariance;
  tracker_.reset(s);
  state_ = LocalizerState::kTracking;
  good_pose_.set(s.pose, odom_latest_);
  window_.reset(d.inlier_fraction);
  evidence_.reset();
  last_t_ = t;
  compass_trust_.decided(t, with_compass);
  search_.stop();
  out.state = LocalizerState::kTracking;
  out.pose_valid = true;
  out.estimate = s;
  std::ostringstream note;
  note << "hypothesis " << d.hypothesis_id << " chosen (score " << d.score << ", "
       << d.survivors << " survivors): tracking";
  out.note = note.str();
}

}  // namespace pm::localize
