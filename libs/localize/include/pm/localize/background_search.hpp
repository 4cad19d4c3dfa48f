#pragma once
// The second opinion while tracking (issue 27, docs/global-localisation.md "The background
// search"). A kidnapped robot's scan still fits the old place moderately for seconds (0.4-0.6
// of it, where a located robot explains 0.9), and a located robot in a poorly mapped stretch
// fits as poorly (0.23-0.3 on Intel): the tracked pose's fit alone cannot tell the two apart.
// What does is a look elsewhere: whether another place explains the scan clearly better.
//
// While the tracked pose's fit stays below suspect_fit, a second Initial Position
// Computation (METHOD §4, the same pm::global::GlobalLocalizer and [global] rules) runs beside
// the tracker on the same scans, seeded with the tracked pose so that it competes. Each scan,
// its best hypothesis (the lowest windowed cost, GlobalCycle::margin) is checked on all the
// scan's points against the tracked pose. A kidnap is declared when, on confirm_scans scans
// in a row, that hypothesis is away from the tracked pose (min_distance_m / min_angle_rad)
// and explains at least min_fit of the scan and fit_gain more than the tracked pose does,
// and the search itself holds it clearly the best (its windowed cost at most max_ratio x
// every other hypothesis'; a look-alike among many is not a place found); or
// when the search decides (its own rules) for such a place. Where it decides for the tracked
// pose, or the fit recovers for calm_s, it stops, and starts again no sooner than retry_s.
// After a kidnap, tracking resumes from the search's decision, or global localisation
// restarts seeded with the place the search found.
// No I/O, no clock.

#include <optional>

#include "pm/common/pose.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/match/perfect_match.hpp"

namespace pm::localize {

// [background] section of the config.
struct BackgroundParams {
  bool enabled = true;
  double suspect_fit = 0.7;
  double calm_s = 3.0;
  double retry_s = 10.0;
  double fit_gain = 0.3;
  double min_fit = 0.7;
  double max_ratio = 0.5;
  int confirm_scans = 3;
  double min_distance_m = 1.0;
  double min_angle_rad = 0.349065850398866;  // 20 degrees (min_angle_deg in the file)
  // The share of work of a search without a compass, where it differs from the initial
  // global localisation's ([global]); 0 = the [global] value. Without a compass the search's
  // hypotheses separate sooner on more points each; with one the Radish splices are all
  // declared within 0.9 s already, so a search with a compass keeps [global] as it is
  // (docs/global-localisation.md "The background search").
  int min_points_per_hypothesis = 0;
  int max_iterations_per_cycle = 0;
  int headings_without_compass = 0;

  // ParamError for the first value out of range (pm/common/params.hpp).
  void validate() const;
};

// The [global] rules a background search without a compass runs: `global` with the
// search's overrides.
global::GlobalParams searchGlobalParams(const global::GlobalParams& global,
                                        const BackgroundParams& background);

// What one step of the search concluded.
struct BackgroundVerdict {
  bool kidnap = false;
  // With a kidnap: the search's decision when it made one (tracking resumes from it at
  // once), else empty (global localisation restarts, seeded with `candidate`).
  std::optional<global::GlobalDecision> decision;
  double tracked_fit = 0.0;    // of the tracked pose, all points
  double candidate_fit = 0.0;  // of the search's best hypothesis, all points
  Pose2D candidate;
};

// The fraction of the scan within [match] inlier_threshold_m of the map at `pose`.
double scanFit(match::PerfectMatcher& checker, const field::DistanceField& field,
               const PointCloud& points, const Pose2D& pose);

class BackgroundSearch {
 public:
  // `field` and `occupancy` must outlive it; `global` and `match` are the Localizer's.
  BackgroundSearch(const field::DistanceField& field, const field::OccupancyGrid2D& occupancy,
                   const BackgroundParams& params, const global::GlobalParams& global,
                   const match::MatchParams& match, const track::OdometryModelParams& odometry);

  void addOdometry(double t, const Pose2D& odometry);
  void addCompass(double t, double heading_rad);

  // One tracking step: its scan, the tracker's pose this step and the fraction of the
  // scan that fits there (InliersAtEstimate::scanFit, scanFit's value). Starts the search
  // when that fit is below suspect_fit (seeded with `tracked`, with the compass when
  // use_compass), runs one cycle of it while it runs.
  BackgroundVerdict step(double t, const PointCloud& points, const Pose2D& tracked,
                         double tracked_fit, bool use_compass);

  bool running() const { return running_; }
  // Whether the search (the one running or the last) was asked for the compass.
  bool withCompass() const { return with_compass_; }
  // Stops it (a new track: a decision, a pose given).
  void stop();
  int starts() const { return starts_; }  // how often it started
  long cycles() const { return cycles_; }  // the scans it ran on

 private:
  bool far(const Pose2D& a, const Pose2D& b) const;
  // Whether the search's best this cycle beats the tracked pose as a kidnap requires.
  bool beats(const PointCloud& points, const Pose2D& candidate, BackgroundVerdict& v);
  void calmDown(double t, double tracked_fit);
  global::GlobalLocalizer& active() { return use_without_ ? *without_compass_ : global_; }

  const field::DistanceField* field_;
  const field::OccupancyGrid2D* occupancy_;
  BackgroundParams params_;
  match::PerfectMatcher checker_;
  global::GlobalLocalizer global_;  // [global] as it is: a search with a compass
  // [global] with the overrides, for a search without a compass; only when they change it.
  std::optional<global::GlobalLocalizer> without_compass_;
  bool use_without_ = false;  // the search running (or the last) uses without_compass_
  bool running_ = false;
  bool with_compass_ = false;
  int confirmed_ = 0;  // scans in a row the best beat the tracked pose
  std::optional<double> calm_since_;
  std::optional<double> quiet_until_;
  int starts_ = 0;
  long cycles_ = 0;
};

}  // namespace pm::localize
