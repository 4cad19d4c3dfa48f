#pragma once
// The rules of one Tracker step, each a small object or function with its params, as
// libs/global/rules.hpp does for METHOD §4; Tracker::addScan applies them in this order
// (docs/odometry-faults.md has the reasons, libs/track/tests/tracker_rules_test.cpp
// checks each on its own):
//   ScanClock       the interval since the previous scan, and whether it ends a gap
//   OdometryFeed    the odometry as it arrives: the step's increment, its timestamps
//   predictStep     METHOD §3 prediction (static growth for a log without odometry)
//   effectivePoints each match's P_match held at [tracking] match_effective_points inliers
//   GapSearch       after a gap: the cheapest match of a grid of starts around it
//   doubtIncrement  rules 1-3: timestamps, the robot's limits, the prediction's gate
//   Recheck         a doubt matched again from the last corrected pose
//   DegradedMatch   a disagreeing match that explains few of its points gives way
//   StallRule       odometry still while the match moved: the match decides alone
//   Acceptance      whether the EKF update may use a match, and why not
// No I/O, no clock.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "pm/common/pose.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/track/ekf.hpp"
#include "pm/track/odometry_check.hpp"
#include "pm/track/tracker_params.hpp"

namespace pm::track {

// ---- Timing and prediction -----------------------------------------------------------

struct ScanInterval {
  double dt = std::numeric_limits<double>::quiet_NaN();  // since the previous scan
  bool after_gap = false;
  double typical_dt = std::numeric_limits<double>::quiet_NaN();  // before this scan
};

// The typical scan interval (running mean over about 20 intervals, gaps left out,
// intervals below min_step_dt_s counted as that long: a logger that stamps scans in
// bunches, as Intel's does, is jitter, and a mean of the raw intervals made every 0.2 s
// a gap) and whether a scan comes after a gap: more than gap_factor x the typical
// interval after the previous one (dropped scans, a blocked driver).
class ScanClock {
 public:
  ScanInterval next(double t, const OdometryCheckParams& params);

 private:
  std::optional<double> last_t_;
  std::optional<double> typical_dt_;
};

// The cumulative odometry as it arrives. Poses are cumulative, so a sample out of time
// order still carries the motion up to it and is kept; rule 1 of docs/odometry-faults.md
// notes it for the step it feeds (kTimeBackward, or kTimeRepeated for a new pose with the
// previous sample's stamp).
class OdometryFeed {
 public:
  void add(double t, const Pose2D& odometry);
  // The increment since the previous step (none before the first sample); the step
  // consumes it.
  std::optional<OdometryIncrement> take(bool omnidirectional);
  // Rule 1's finding since the previous step, then cleared.
  OdometryFault takeTimeFault();
  // A new start (Tracker::reset): the next increment begins at the latest sample.
  void restart() { last_step_ = latest_; }

 private:
  std::optional<Pose2D> last_step_;  // odometry at the previous step
  std::optional<Pose2D> latest_;
  std::optional<double> latest_t_;
  OdometryFault time_fault_ = OdometryFault::kNone;
};

// Per-step variances of a log without odometry ([tracking] no_odometry_sigma_*).
Eigen::Vector3d noOdometryVariances(const TrackingParams& params);

// METHOD §3 prediction with the step's increment; without one the pose stays and the
// covariance grows by noOdometryVariances, so the match decides.
void predictStep(EkfState& state, const std::optional<OdometryIncrement>& inc,
                 const TrackerParams& params);

// ---- Acceptance ----------------------------------------------------------------------

// Why the EKF update may not use a match (the texts are the steps CSV's notes).
enum class Refusal {
  kNone,
  kMatchFailed,       // "match failed: <the matcher's reason>"
  kTooFewPoints,      // "too few points"
  kFewInliers,        // "inlier fraction below min_inlier_fraction"
  kCorrectionXy,      // "correction above max_correction_xy_m"
  kCorrectionTheta,   // "correction above max_correction_theta_deg"
};
std::string describe(Refusal r, const match::MatchResult& m);

// [tracking]: a match is usable with at least min_points points and min_inlier_fraction
// inliers, and accepted from its start when it is usable and moves the pose by at most
// max_correction_* (0: no limit), unless it explains at least
// large_correction_min_inlier_fraction of the points. The one acceptance test of the
// tracker: the update, the re-match and the gap search all ask it.
struct Acceptance {
  const TrackingParams* params;
  Refusal refusal(const match::MatchResult& m, const Pose2D& start) const;
  bool usable(const match::MatchResult& m) const;
  bool accepts(const match::MatchResult& m, const Pose2D& start) const {
    return refusal(m, start) == Refusal::kNone;
  }
};

// [tracking] match_effective_points: a match with more inliers (inlier_fraction x
// points_used) than match_effective_points has its P_match scaled by inliers /
// match_effective_points, the information K / d2E of METHOD §2 held at that count
// instead of growing with every neighbouring beam. Off (0), a match with no more inliers
// than that, or a failed match: unchanged. Each fresh match of the tracker goes through
// it once, before the gate of the odometry check sees it.
void effectivePoints(match::MatchResult& m, const TrackingParams& params);

// ---- After a gap ---------------------------------------------------------------------

// docs/odometry-faults.md, "after a gap": the prediction holds the odometry of the whole
// gap, which can leave RPROP's basin. The scan is matched from a 3 x 3 x 3 grid of starts
// gap_search_* apart around the prediction; the cheapest usable result wins when it
// costs less than recheck_cost_ratio x the prediction's own match (two RPROP runs into
// the same minimum differ by a few per cent; where the map is poor, neighbouring minima
// cost about the same). The prediction's covariance then grows by searchVariances() (one
// sigma of the search region), so the update follows it.
struct GapSearch {
  const OdometryCheckParams* params;
  // On, after a gap, with an increment to distrust and a region to search.
  bool applies(bool has_increment, bool after_gap) const;
  // The winner, or nullopt when the prediction's own match stands.
  std::optional<match::MatchResult> search(match::PerfectMatcher& matcher,
                                           const field::DistanceField& field,
                                           const PointCloud& points, const Pose2D& prediction,
                                           const match::MatchResult& own,
                                           const Acceptance& acceptance) const;
  Eigen::Vector3d searchVariances() const;
};

// ---- Doubting the increment ----------------------------------------------------------

struct Doubt {
  OdometryFault fault = OdometryFault::kNone;  // kNone: the increment stands
  std::string why;   // in words, for the note
  double m2 = 0.0;   // rule 3's squared Mahalanobis distance (0 when not measured)
};

// Rules 1-3 of docs/odometry-faults.md, the first that holds: the odometry's timestamps
// out of order (time_fault from OdometryFeed), the increment beyond the robot's limits in
// dt, the match (when usable) outside the gate of P_pred + P_match around the prediction.
Doubt doubtIncrement(OdometryFault time_fault, const OdometryIncrement& inc, double dt,
                     const EkfState& prediction, const match::MatchResult& match,
                     bool match_usable, const OdometryCheckParams& params);

// A doubted step is matched again from the last corrected pose, without the increment.
struct Recheck {
  const OdometryCheckParams* params;
  // Always after rules 1-2; after rule 3 only when the increment moved the start by at
  // least recheck_min_* (a smaller one cannot have left RPROP's basin, and the second
  // match would find the same minimum).
  bool worthwhile(OdometryFault fault, const OdometryIncrement& inc) const;
  // Does `alt` (from the last corrected pose) explain the scan better than `own` (from
  // the prediction)? A match the acceptance would refuse from its start explains nothing:
  // alt must be accepted, and wins outright when own is not. Otherwise the lower cost E
  // (METHOD §2) on the same points wins; after rule 3 (a plausible increment the match
  // merely disagrees with) only below recheck_cost_ratio x own's cost.
  bool better(OdometryFault fault, const match::MatchResult& alt, const Pose2D& prior,
              const match::MatchResult& own, const Pose2D& prediction,
              const Acceptance& acceptance) const;
};

// A match that disagrees with the prediction (rule 3) and explains less than
// degraded_inlier_fraction of its points is degraded (phantom returns, people in front of
// the laser, a part of the world the map lacks): no evidence that the robot moved, so it
// is checked before the stall rule, and its covariance is widened to the gate
// (widenedToGate) so that the odometry carries the step.
struct DegradedMatch {
  const OdometryCheckParams* params;
  bool applies(const match::MatchResult& m) const {
    return m.inlier_fraction < params->degraded_inlier_fraction;
  }
};

// Robust outlier handling of a degraded match (off by default, outlier_max_fraction = 0;
// docs/odometry-faults.md has the figures): matched again from the prediction without the
// short outliers there (withoutShortOutliers), then once more without those at that
// match, as a trimmed estimator does. The result is used when it is sound: not degraded
// on its own points and accepted from the prediction (not the gate: with the filter's
// overconfidence, docs/accuracy.md NEES, a sound match is outside it on half of the clean
// steps). Its inlier fraction then counts every point of the scan (the dropped ones are
// outliers: the LOST rules must still see a scan that fits poorly).
struct OutlierTrim {
  const OdometryCheckParams* params;
  std::optional<match::MatchResult> rematch(match::PerfectMatcher& matcher,
                                            const field::DistanceField& field,
                                            const PointCloud& points,
                                            const match::MatchResult& own,
                                            const Pose2D& prediction,
                                            const Acceptance& acceptance) const;
};

// The scan without its short outliers when the robot is at `pose`: a point farther than
// max_d_m from the map is dropped when its beam from the robot reaches it without passing
// a mapped wall (the field along the beam never falls below one cell): phantom returns
// and people are such short ranges in free space. A far point beyond a wall is kept: it
// is evidence against the pose, not an outlier. Non-finite points are left out.
PointCloud withoutShortOutliers(const field::DistanceField& field, const PointCloud& points,
                                const Pose2D& pose, double max_d_m);

// A stall: after rule 3, the increment is "no motion" (isStill) while the match moved at
// least stall_min_motion_* from the last corrected pose (more than a match at standstill
// jitters). For that step there is no odometry: the match decides, with the growth of a
// log without odometry.
struct StallRule {
  const OdometryCheckParams* params;
  bool applies(const OdometryIncrement& inc, const match::MatchResult& m,
               const Pose2D& prior) const;
};

}  // namespace pm::track
