#pragma once
// The localiser: Initial Position Computation (METHOD §4, pm::global) hands over to
// Position Tracking (METHOD §3, pm::track), and a match that stays bad sends it back:
//   INITIALISING -> TRACKING -> LOST -> INITIALISING -> ...
// Started either with an initial pose (tracking from the first scan) or global. No I/O
// and no clock, like the two parts it drives. docs/global-localisation.md.

#include <optional>
#include <string>

#include "pm/field/distance_field.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/localize/background_search.hpp"
#include "pm/localize/lost_rules.hpp"
#include "pm/track/tracker.hpp"

namespace pm::localize {

// [lost] section of the config. The tracker's inlier fraction (0 for a failed match),
// low-pass filtered with time constant filter_tau_s, below min_inlier_fraction for at
// least time_s (log time) makes the localiser LOST; global localisation restarts, seeded
// with the last good pose. Measured on the Radish logs (docs/global-localisation.md): a
// located robot's inlier fraction has p1 0.59 (Intel) / 0.74 (FR079), a wrong lock's
// median is about 0.3, a kidnapped robot's 0.3-0.45.
//
// A second, faster rule accumulates evidence (a CUSUM test, docs/global-localisation.md):
// a step whose match the tracker could not use (rejected: failed, too few inliers, too
// far from the prediction) adds (evidence_inlier_fraction - f) x dt when f is below
// evidence_inlier_fraction, where f is the fraction of the scan that fits the map
// (D < [match] inlier_threshold_m) at the step's estimate, the pose this step outputs (a
// match that explains the scan somewhere else does not vouch for it); any step with f
// above it drains the sum by as much; the sum stays >= 0. dt is capped at
// evidence_max_step_s. LOST when the sum exceeds evidence_limit (fraction x s): with f
// about 0.3 that is two seconds; and not before evidence_min_scans rejected matches in
// a row. evidence_limit = 0 turns the rule off.
struct LostParams {
  bool enabled = true;
  double min_inlier_fraction = 0.5;
  double filter_tau_s = 1.0;
  double time_s = 2.5;
  double evidence_inlier_fraction = 0.4;
  double evidence_limit = 0.2;
  double evidence_max_step_s = 0.5;
  // ... and only after this many consecutive scans whose match the tracker could not use
  // (a log of one scan a second must not go LOST on two bad scans).
  int evidence_min_scans = 3;
  // A LOST within this long after a decision made with the compass restarts without the
  // compass: a compass that is wrong all the time leads to wrong decisions that do not
  // hold, and must not lead to the same one again.
  double compass_trust_s = 30.0;

  // ParamError for the first value out of range (pm/common/params.hpp).
  void validate() const;
};

struct LocalizerParams {
  track::TrackerParams tracking;  // [tracking], [odometry], [odometry_check], [match], [rprop]
  global::GlobalParams global;    // [global]
  LostParams lost;                // [lost]
  BackgroundParams background;    // [background]

  // Each part's validate(), its error naming the part's section.
  void validate() const;
};

enum class LocalizerState { kInitialising, kTracking, kLost };
const char* toString(LocalizerState s);  // "INITIALISING", "TRACKING", "LOST"

struct LocalizerStep {
  double t = 0.0;
  LocalizerState state = LocalizerState::kInitialising;
  // False while initialising and on the LOST step: no pose is output then.
  bool pose_valid = false;
  track::EkfState estimate;                      // meaningful when pose_valid
  std::optional<track::StepResult> tracking;  // when the tracker ran this step
  std::optional<global::GlobalCycle> global;     // when global localisation ran this step
  std::string note;                              // why the state changed, when it did
};

class Localizer {
 public:
  // `field` and `occupancy` (the map's cells, for the hypothesis grid) must outlive it.
  // Throws ParamError (an std::invalid_argument) for params out of range.
  Localizer(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
            LocalizerParams params);

  // Tracking from a known pose (as pm-localize without --global); use_compass is for the
  // global localisation after a LOST.
  void startTracking(const Pose2D& pose, bool use_compass = true);
  // The same with the start covariance given (x, y, theta; a robot told where it is).
  void startTracking(const Pose2D& pose, const Eigen::Matrix3d& covariance,
                     bool use_compass = true);
  // Global localisation, optionally seeded and with or without the compass.
  void startGlobal(std::optional<Pose2D> seed = {}, bool use_compass = true);

  void addOdometry(double t, const Pose2D& odometry);
  void addCompass(double t, double heading_rad);
  LocalizerStep addScan(double t, const PointCloud& points);

  LocalizerState state() const { return state_; }
  const global::GlobalLocalizer& global() const { return global_; }
  const track::Tracker& tracker() const { return tracker_; }
  const LocalizerParams& params() const { return params_; }
  int restarts() const { return restarts_; }  // LOST -> INITIALISING transitions
  // The background search's starts, the scans it ran on, and the kidnaps it declared.
  int backgroundStarts() const { return search_.starts(); }
  long backgroundCycles() const { return search_.cycles(); }
  int kidnaps() const { return kidnaps_; }
  double inlierFiltered() const { return window_.filtered(); }
  double lostEvidence() const { return evidence_.sum(); }
  double lastFit() const { return last_fit_; }  // f of the last tracking step

 private:
  // addScan in each state, and its steps (pm/localize/lost_rules.hpp has the rules).
  LocalizerStep trackingStep(double t, const PointCloud& points);
  LocalizerStep initialisingStep(double t, const PointCloud& points);
  // The fast rule on one tracking step: whether it holds LOST (false when off or when the
  // scan has too few points to say anything).
  bool weighEvidence(InliersAtEstimate& at_estimate, const track::StepResult& r, double dt);
  // LOST: global localisation restarts, seeded with the last good pose carried by the
  // odometry since.
  void lose(double t, bool window_lost, LocalizerStep& out);
  // The background search found a place that explains the scan clearly better.
  void kidnapped(double t, const BackgroundVerdict& v, LocalizerStep& out);
  // Global localisation again after a LOST, on the grid already laid.
  void restartGlobal(std::optional<Pose2D> seed, bool use_compass);
  // Leaves TRACKING: this step outputs no pose.
  void leaveTracking(LocalizerStep& out);
  // The compass for a global localisation that starts at t (CompassTrust).
  bool compassAt(double t) const;
  // METHOD §4.2.5: Position Tracking starts from the chosen hypothesis.
  void beginTracking(double t, const global::GlobalDecision& d, bool with_compass,
                     LocalizerStep& out);

  const field::DistanceField* field_;
  const field::OccupancyGrid2D* occupancy_;
  LocalizerParams params_;
  match::PerfectMatcher checker_;  // the scan-only check at the estimate
  track::Tracker tracker_;
  global::GlobalLocalizer global_;
  BackgroundSearch search_;
  LocalizerState state_ = LocalizerState::kInitialising;
  bool use_compass_ = true;
  bool started_ = false;
  InlierWindow window_;
  LostEvidence evidence_;
  double last_fit_ = 1.0;
  std::optional<double> last_t_;  // of the last tracking step
  CompassTrust compass_trust_;
  GoodPose good_pose_;
  std::optional<Pose2D> odom_latest_;
  int restarts_ = 0;
  int kidnaps_ = 0;
};

}  // namespace pm::localize
