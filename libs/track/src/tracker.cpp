#include "pm/track/tracker.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "pm/common/params.hpp"

namespace pm::track {

void TrackingParams::validate() const {
  checkRange("init_sigma_xy_m", init_sigma_xy_m, 0.0001, 100.0);
  checkDegrees("init_sigma_theta_deg", init_sigma_theta_rad, 0.001, 180.0);
  checkRange("no_odometry_sigma_xy_m", no_odometry_sigma_xy_m, 0.0001, 100.0);
  checkDegrees("no_odometry_sigma_theta_deg", no_odometry_sigma_theta_rad, 0.001, 180.0);
  checkRange("min_points", min_points, 1, 1000000);
  checkRange("min_inlier_fraction", min_inlier_fraction, 0.0, 1.0);
  checkRange("max_correction_xy_m", max_correction_xy_m, 0.0, 100.0);
  checkDegrees("max_correction_theta_deg", max_correction_theta_rad, 0.0, 180.0);
  checkRange("large_correction_min_inlier_fraction", large_correction_min_inlier_fraction, 0.0,
             1.0);
  checkThat(large_correction_min_inlier_fraction >= min_inlier_fraction,
            "large_correction_min_inlier_fraction",
            "a value >= min_inlier_fraction (" + std::to_string(min_inlier_fraction) + ")");
  checkRange("match_lc_m", match_lc_m, 0.0, 100.0);
  // The tracker's matcher takes it as lc_m, whose range starts at 0.01.
  checkThat(match_lc_m == 0.0 || match_lc_m >= 0.01, "match_lc_m",
            "0 (the [match] lc_m) or a value in [0.01, 100]");
  // Below one point the cap would scale every match up; 1e6 is past any scan's count.
  checkThat(match_effective_points == 0.0 ||
                (match_effective_points >= 1.0 && match_effective_points <= 1e6),
            "match_effective_points", "0 (off) or a value in [1, 1e6]");
}

void TrackerParams::validate() const {
  inSection("tracking", [&] { tracking.validate(); });
  inSection("odometry", [&] { odometry.validate(); });
  inSection("odometry_check", [&] { odometry_check.validate(); });
  inSection("match", [&] { match.validate(); });
}

const char* toString(StepState s) {
  switch (s) {
    case StepState::kTracking: return "TRACKING";
    case StepState::kPredictOnly: return "PREDICT_ONLY";
  }
  return "UNKNOWN";
}

namespace {

TrackerParams validated(TrackerParams p) {
  p.validate();
  return p;
}

// The tracker's own Lc ([tracking] match_lc_m), global localisation keeps [match] lc_m.
match::MatchParams trackingMatchParams(const TrackerParams& p) {
  match::MatchParams m = p.match;
  if (p.tracking.match_lc_m > 0) m.lc_m = p.tracking.match_lc_m;
  return m;
}

std::string joined(const std::string& a, const std::string& b) {
  return a.empty() ? b : a + "; " + b;
}

std::string format(const char* fmt, double a, double b) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

Tracker::Tracker(const field::DistanceField& field, TrackerParams params)
    : field_(&field),
      params_(validated(std::move(params))),
      matcher_(trackingMatchParams(params_)) {}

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
  odometry_.restart();
}

match::MatchResult Tracker::matchFrom(const PointCloud& points, const Pose2D& start) {
  match::MatchResult m = matcher_.match(*field_, points, start);
  effectivePoints(m, params_.tracking);
  return m;
}

void Tracker::addOdometry(double t, const Pose2D& odometry) { odometry_.add(t, odometry); }

StepResult Tracker::addScan(double t, const PointCloud& points) {
  StepResult out;
  out.t = t;
  const ScanInterval interval = clock_.next(t, params_.odometry_check);
  const EkfState prior = state_;  // the last corrected pose
  const std::optional<OdometryIncrement> inc = odometry_.take(params_.odometry.omnidirectional);
  predictStep(state_, inc, params_);  // METHOD §3 prediction
  out.points = static_cast<std::size_t>(points.cols());
  out.match = matchFrom(points, state_.pose);
  const std::string gap_note = searchAfterGap(points, inc.has_value(), interval, out);
  const OdometryFault time_fault = odometry_.takeTimeFault();
  if (params_.odometry_check.enabled && inc) {
    const Doubt doubt = doubtIncrement(time_fault, *inc, interval.dt, state_, out.match,
                                       acceptance().usable(out.match), params_.odometry_check);
    if (doubt.fault != OdometryFault::kNone) {
      handleDoubt(points, *inc, interval.dt, prior, doubt, out);
    }
  }
  if (!gap_note.empty()) out.note = joined(out.note, gap_note);
  updateWithMatch(prior, interval.dt, out);
  out.state = state_;
  return out;
}

std::string Tracker::searchAfterGap(const PointCloud& points, bool has_increment,
                                    const ScanInterval& interval, StepResult& out) {
  const GapSearch gap{&params_.odometry_check};
  if (!gap.applies(has_increment, interval.after_gap)) return "";
  std::optional<match::MatchResult> best =
      gap.search(matcher_, *field_, points, state_.pose, out.match, acceptance());
  if (!best) return "";
  out.match = std::move(*best);
  effectivePoints(out.match, params_.tracking);
  state_.covariance += gap.searchVariances().asDiagonal();
  return format("after a gap of %.2f s in the scans (typical interval %.2f s): the match "
                "from the search around the prediction",
                interval.dt, interval.typical_dt);
}

// docs/odometry-faults.md, "A doubted step", in the order the rules are tried. The note
// says what the doubt was and what the step did about it.
void Tracker::handleDoubt(const PointCloud& points, const OdometryIncrement& inc, double dt,
                          const EkfState& prior, const Doubt& doubt, StepResult& out) {
  const OdometryCheckParams& oc = params_.odometry_check;
  const Recheck recheck{&oc};
  const bool rechecked = recheck.worthwhile(doubt.fault, inc);
  match::MatchResult alt;
  if (rechecked) alt = matchFrom(points, prior.pose);
  OdometryFault fault = doubt.fault;
  std::string what;
  if (rechecked && recheck.better(doubt.fault, alt, prior.pose, out.match, state_.pose,
                                  acceptance())) {
    out.match = alt;
    out.odometry_distrusted = out.odometry_doubted = true;
    if (doubt.fault == OdometryFault::kDisagrees) {
      state_.pose = prior.pose;  // the increment's direction is wrong, its size is not
    } else {
      state_ = prior;
      state_.covariance += distrustedProcessNoise(dt, oc);
    }
    what = "matched again from the last corrected pose without the increment, which fits "
           "the scan better: used instead";
  } else if (doubt.fault == OdometryFault::kTooFast) {
    state_.covariance += distrustedProcessNoise(dt, oc);
    out.odometry_doubted = true;
    what = "the increment is kept with the uncertainty the robot's limits allow, for the "
           "match to decide";
  } else if (doubt.fault == OdometryFault::kDisagrees && DegradedMatch{&oc}.applies(out.match)) {
    // Checked before the stall rule: a degraded match is no evidence that the robot moved.
    fault = giveWay(points, doubt, out, &what);
  } else if (doubt.fault == OdometryFault::kDisagrees &&
             StallRule{&oc}.applies(inc, out.match, prior.pose)) {
    fault = OdometryFault::kStall;
    state_.covariance += noOdometryVariances(params_.tracking).asDiagonal();
    out.odometry_doubted = true;
    what = format("the odometry reports no motion but the match moved the pose %.3f m / "
                  "%.1f deg: this step is matched as without odometry",
                  std::hypot(out.match.pose.x - prior.pose.x, out.match.pose.y - prior.pose.y),
                  rad2deg(std::abs(wrapAngle(out.match.pose.theta - prior.pose.theta))));
  } else {
    // Which of the two is wrong cannot be told from one step: METHOD §3 as it is.
    what = rechecked ? "the match from the last corrected pose fits no better: the "
                       "odometry is used"
                     : "too small an increment to have moved the match out of its basin: "
                       "the odometry is used";
  }
  out.odometry_fault = fault;
  out.note = doubt.why + ": " + what;
}

// A degraded match gives way: its outliers trimmed (OutlierTrim, off by default) when that
// leaves a sound match, else its covariance widened to the gate so that the odometry
// carries the step.
OdometryFault Tracker::giveWay(const PointCloud& points, const Doubt& doubt, StepResult& out,
                               std::string* what) {
  const OdometryCheckParams& oc = params_.odometry_check;
  const std::string few = format("the match explains only %.0f %% of its points (below "
                                 "degraded_inlier_fraction %.2f)",
                                 100.0 * out.match.inlier_fraction, oc.degraded_inlier_fraction);
  std::optional<match::MatchResult> trimmed = OutlierTrim{&oc}.rematch(
      matcher_, *field_, points, out.match, state_.pose, acceptance());
  if (trimmed) {
    out.match = std::move(*trimmed);
    effectivePoints(out.match, params_.tracking);
    *what = few + ": matched again without the points far from the map, which fits";
    return OdometryFault::kOutliersRemoved;
  }
  out.match.covariance =
      widenedToGate(out.match.covariance, state_.covariance, doubt.m2, oc.gate_chi2);
  *what = few + ": its covariance is widened to the gate, the odometry carries the step";
  return OdometryFault::kMatchDegraded;
}

// METHOD §3 update with P_match of METHOD §2, when the acceptance lets the match through.
void Tracker::updateWithMatch(const EkfState& prior, double dt, StepResult& out) {
  const Refusal refusal = acceptance().refusal(out.match, state_.pose);
  if (refusal == Refusal::kNone) {
    update(state_, out.match.pose, out.match.covariance);
    out.step_state = StepState::kTracking;
  } else {
    out.note = joined(out.note, describe(refusal, out.match));
  }
  if (out.step_state != StepState::kTracking &&
      out.odometry_fault == OdometryFault::kTooFast && !out.odometry_distrusted) {
    // No match to vouch for it: an increment the robot cannot have made is not applied
    // blindly (a jump that never happened would stay in the estimate for good).
    state_ = prior;
    state_.covariance += distrustedProcessNoise(dt, params_.odometry_check);
    out.note += "; the increment beyond the robot's limits is not applied";
  }
}

}  // namespace pm::track
