#pragma once
// The Tracker's parameters (METHOD §3): [tracking] and the sections of the stages it
// drives, [odometry], [odometry_check] and [match] (with [rprop]). Each struct checks its
// own ranges (validate(), pm/common/params.hpp); the Tracker's constructor and the INI
// loader call them.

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
  // estimate snaps back where the scan fits the map well. At least min_inlier_fraction:
  // below it the exception would cover every usable match and the limits would never act.
  double large_correction_min_inlier_fraction = 0.85;
  // Lc of the tracker's own matches (0 = [match] lc_m, METHOD §2 as it is); global
  // localisation keeps [match] lc_m. Not in METHOD: Lc sets both the basin (a large Lc
  // keeps a pull far from the walls, which a search from a 2 m grid of hypotheses needs)
  // and how much a point the map does not explain (a person, a moved chair, an open door)
  // pulls on the solution: a point 0.3 m off pulls with 84 % of a quadratic cost's force
  // at Lc = 1 m and with 25 % at Lc = 0.3 m. A tracker starts within centimetres of the
  // minimum and needs the second more than the first (docs/accuracy.md, ablation).
  double match_lc_m = 0.0;
  // Not in METHOD: P_match = K / d2E (METHOD §2) shrinks as 1/N with the N points that
  // shape the cost's minimum, as if their errors were independent. Neighbouring beams
  // share theirs (the same wall, the map's cells, the reference), so past a count the
  // scan carries no more information: when > 0, a match with more inliers than this
  // has its P_match scaled by inliers / match_effective_points (effectivePoints() of
  // pm/track/tracker_rules.hpp; docs/accuracy.md, "Every config's NEES"). 0: METHOD §2
  // as it is, P_match for every count.
  double match_effective_points = 0.0;

  // ParamError for the first value out of range (pm/common/params.hpp).
  void validate() const;
};

// The tracker's parameters: [tracking], [odometry], [odometry_check], [match] and [rprop]
// of the config.
struct TrackerParams {
  TrackingParams tracking;
  OdometryModelParams odometry;
  OdometryCheckParams odometry_check;  // [odometry_check], docs/odometry-faults.md
  match::MatchParams match;

  // Each part's validate(), its error naming the part's section.
  void validate() const;
};

}  // namespace pm::track
