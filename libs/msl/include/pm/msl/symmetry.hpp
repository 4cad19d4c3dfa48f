#pragma once
// The MSL field is symmetric under a half turn about the centre spot: line points alone
// fit a pose and its twin equally well. The check pm-localize makes when it decides
// without a compass (docs/msl.md, "Field symmetry").
#include "pm/common/pose.hpp"
#include "pm/field/distance_field.hpp"
#include "pm/match/perfect_match.hpp"

namespace pm::msl {

// The pose turned by 180 degrees about the field centre (the world origin).
inline Pose2D twinPose(const Pose2D& p) { return {-p.x, -p.y, wrapAngle(p.theta + kPi)}; }

struct SymmetryCheck {
  double cost = 0.0;       // METHOD §2 E at the pose
  double twin_cost = 0.0;  // at the twin, after its own Perfect Match
  std::size_t points = 0;
  // The pose is not told from its twin: the twin's cost is not above cost / score_ratio
  // (METHOD §4.2.5's margin for choosing one hypothesis over another), or the two differ
  // by less than min_gap_per_point per point. The ratio alone means nothing when both fit
  // (simulated points fit to ~1e-5 per point, and noise decides which is half the other):
  // 0.002 per point is the cost of every point ~4.5 cm further from a line.
  bool ambiguous = true;
};

// The half told by where the robot started (issue 27): an MSL robot enters the field in
// its own half (kick-off), so [global]'s prior region can be that half. The global
// localiser lays hypotheses there only and kills one whose start (its pose taken back
// along the odometry) lies more than prior_margin_m outside it, which is where the twin
// of a robot that started in the region started. `start` is the decision's start pose
// (GlobalDecision::start_pose); `outside_m(pose)` how far a pose lies outside the region
// (0 inside, and everywhere without one). Told when the start is within the margin and
// its twin is not; a robot that started within the margin of the halfway line (the
// kick-off taker at the centre spot) is not told.
template <class OutsideM>
bool regionTellsTheHalf(const Pose2D& start, OutsideM outside_m, double margin_m) {
  return outside_m(start) <= margin_m && outside_m(twinPose(start)) > margin_m;
}

SymmetryCheck checkSymmetry(const field::DistanceField& field, const PointCloud& points,
                            const Pose2D& pose, double score_ratio = 0.5,
                            const match::MatchParams& params = {}, double min_gap_per_point = 0.002);

}  // namespace pm::msl
