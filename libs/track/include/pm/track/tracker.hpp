#pragma once
// Position Tracking (METHOD §3): the tracker, one EKF step per laser scan (odometry
// prediction, Perfect Match, update), odometry fed as it arrives. pm::localize::Localizer
// drives it (the log replayer and the on-robot loop through it), so it does no I/O and
// owns no clock. A step is the rules of pm/track/tracker_rules.hpp in order.

#include <optional>
#include <string>

#include "pm/field/distance_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/track/ekf.hpp"
#include "pm/track/odometry_check.hpp"
#include "pm/track/tracker_params.hpp"
#include "pm/track/tracker_rules.hpp"

namespace pm::track {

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
  std::string note;             // what the odometry check did, why a step was prediction only
  // The odometry check (docs/odometry-faults.md). odometry_fault: the rule that
  // questioned this step's increment (kNone: none did, or the check is off).
  OdometryFault odometry_fault = OdometryFault::kNone;
  // The doubt held: the step did not use the increment as METHOD §3 does. It was replaced
  // by the match from the last corrected pose (then odometry_distrusted), held to what
  // the robot's limits allow (an increment beyond them), or set aside for the match alone
  // (a stall). A disagreement the odometry's own match explains as well is no doubt (most
  // of rule 3's: its gate is tuned tight, docs/odometry-faults.md), nor is a degraded
  // match that the odometry carries.
  bool odometry_doubted = false;
  bool odometry_distrusted = false;
  std::size_t points = 0;       // points given to the matcher
  double match_time_us = 0.0;   // filled by the caller that owns a clock
};

class Tracker {
 public:
  // Throws ParamError (an std::invalid_argument) for params out of range.
  Tracker(const field::DistanceField& field, TrackerParams params);

  void reset(const Pose2D& pose);
  void reset(const EkfState& state);
  const EkfState& state() const { return state_; }
  const TrackerParams& params() const { return params_; }

  // Cumulative odometry pose at time t. The increment since the last step is applied at
  // the next scan.
  void addOdometry(double t, const Pose2D& odometry);

  // One step: predict with the odometry since the previous scan (or statically if the
  // log has none), Perfect Match from the prediction, the odometry check, EKF update.
  StepResult addScan(double t, const PointCloud& points);

 private:
  // The tracker's Perfect Match from a start, its P_match through effectivePoints().
  match::MatchResult matchFrom(const PointCloud& points, const Pose2D& start);
  // The steps of addScan after the prediction and the match, in order. searchAfterGap
  // returns its note ("" when the prediction's own match stands).
  std::string searchAfterGap(const PointCloud& points, bool has_increment,
                             const ScanInterval& interval, StepResult& out);
  void handleDoubt(const PointCloud& points, const OdometryIncrement& inc, double dt,
                   const EkfState& prior, const Doubt& doubt, StepResult& out);
  OdometryFault giveWay(const PointCloud& points, const Doubt& doubt, StepResult& out,
                        std::string* what);
  void updateWithMatch(const EkfState& prior, double dt, StepResult& out);

  const field::DistanceField* field_;
  TrackerParams params_;
  match::PerfectMatcher matcher_;
  EkfState state_;
  // The rules of a step (pm/track/tracker_rules.hpp) point into params_ and are made
  // where they are used, so a copied Tracker's point into its own; these keep state.
  Acceptance acceptance() const { return Acceptance{&params_.tracking}; }
  ScanClock clock_;
  OdometryFeed odometry_;
};

}  // namespace pm::track
