#pragma once
// Position Tracking (METHOD §3): the tracker, one EKF step per laser scan (odometry
// prediction, Perfect Match, update), odometry fed as it arrives. pm::localize::Localizer
// drives it (the log replayer and the on-robot loop through it), so it does no I/O and
// owns no clock.

#include <optional>
#include <string>

#include "pm/field/distance_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/track/ekf.hpp"
#include "pm/track/odometry_check.hpp"

namespace pm::track {

// [tracking] section of the config.
struct TrackingParams {
  // Initial covariance around the given start pose.
  double init_sigma_xy_m = 0.2;
  double init_sigma_theta_rad = 0.0873;  // 5 degrees
  // Used when the log has no odometry: per-step growth, so the match decides alone.
  double no_odometry_sigma_xy_m = 0.3;
  double no_odometry_sigma_theta_rad = 0.1745;  // 10 degrees
  // A match is used only with at least this many points and this inlier fraction;
  // otherwise the step is prediction only.
  int min_points = 10;
  double min_inlier_fraction = 0.2;
  // A match that moves the pose further than this from the prediction is rejected (0
  // turns a limit off). Not in METHOD §3: RPROP's basin is about 0.35 m (METHOD §4), so a
  // larger correction in one step is more likely a wrong minimum (a part of the world the
  // map lacks, a corridor) than odometry error; the step is then prediction only.
  double max_correction_xy_m = 0.3;
  double max_correction_theta_rad = 0.1745;  // 10 degrees
  // ... unless the match explains at least this fraction of the points, so that a drifted
  // estimate snaps back where the scan fits the map well.
  double large_correction_min_inlier_fraction = 0.85;
  // Lc of the tracker's own matches (0 = [match] lc_m, METHOD §2 as it is); global
  // localisation keeps [match] lc_m. Not in METHOD: Lc sets both the basin (a large Lc
  // keeps a pull far from the walls, which a search from a 2 m grid of hypotheses needs)
  // and how much a point the map does not explain (a person, a moved chair, an open door)
  // pulls on the solution: a point 0.3 m off pulls with 84 % of a quadratic cost's force
  // at Lc = 1 m and with 25 % at Lc = 0.3 m. A tracker starts within centimetres of the
  // minimum and needs the second more than the first (docs/accuracy.md, ablation).
  double match_lc_m = 0.0;
};

// The tracker's parameters: [tracking], [odometry], [match] and [rprop] of the config.
struct TrackerParams {
  TrackingParams tracking;
  OdometryModelParams odometry;
  OdometryCheckParams odometry_check;  // [odometry_check], docs/odometry-faults.md
  match::MatchParams match;
};

enum class StepState {
  kTracking,      // predicted and updated with a good match
  kPredictOnly,   // no usable points or a rejected match: odometry only
};
const char* toString(StepState s);

struct StepResult {
  double t = 0.0;
  EkfState state;        // after the step
  match::MatchResult match;     // the Perfect Match run of this step (status says if any)
  StepState step_state = StepState::kPredictOnly;
  std::string note;             // why a step was prediction only, or the odometry doubted
  // Set when the step's odometry was doubted (docs/odometry-faults.md); then
  // odometry_distrusted says whether the match from the last corrected pose, without
  // the increment, explained the scan better and was used instead.
  OdometryFault odometry_fault = OdometryFault::kNone;
  bool odometry_distrusted = false;
  std::size_t points = 0;       // points given to the matcher
  double match_time_us = 0.0;   // filled by the caller that owns a clock
};

class Tracker {
 public:
  Tracker(const field::DistanceField& field, TrackerParams params);

  void reset(const Pose2D& pose);
  void reset(const EkfState& state);
  const EkfState& state() const { return state_; }
  const TrackerParams& params() const { return params_; }

  // Cumulative odometry pose at time t. The increment since the last step is applied at
  // the next scan.
  void addOdometry(double t, const Pose2D& odometry);

  // One step: predict with the odometry since the previous scan (or statically if the
  // log has none), Perfect Match from the prediction, EKF update.
  StepResult addScan(double t, const PointCloud& points);

 private:
  const field::DistanceField* field_;
  TrackerParams params_;
  match::PerfectMatcher matcher_;
  EkfState state_;
  bool usable(const match::MatchResult& m) const;
  // usable and within the max_correction limits from `start` (or a large inlier share).
  bool acceptable(const match::MatchResult& m, const Pose2D& start) const;

  std::optional<Pose2D> odom_last_step_;  // odometry at the previous step
  std::optional<Pose2D> odom_latest_;
  std::optional<double> odom_latest_t_;
  std::optional<double> last_scan_t_;
  OdometryFault odom_time_fault_ = OdometryFault::kNone;  // since the last step
  // docs/odometry-faults.md: cost per point of the recent good matches (low-pass) and
  // the typical scan interval, for the degraded-match and after-gap rules.
  std::optional<double> typical_cost_per_point_;
  std::optional<double> typical_dt_;
  bool degraded(const match::MatchResult& m) const;
};

}  // namespace pm::track
