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
// (GlobalDecision::start_pose), `prior` the [global] parameters
// (global::GlobalParams::priorRulesOutStart, the kill rule's own test). Told when the
// region rules out the twin's start and not this one; a robot that started within
// prior_margin_m of the halfway line (the kick-off taker at the centre spot) is not told.
// (A template, so that pm::msl needs no pm::global.)
template <class Prior>
bool regionTellsTheHalf(const Pose2D& start, const Prior& prior) {
  const Pose2D twin = twinPose(start);
  return !prior.priorRulesOutStart(start.x, start.y) && prior.priorRulesOutStart(twin.x, twin.y);
}

// The robot's own half as the prior region: x < 0 when it starts there, x >= 0 otherwise
// (the world origin at the centre spot), the keys docs/msl.md gives for the INI.
template <class Prior>
void setOwnHalfAsPrior(Prior& prior, double start_x) {
  constexpr double kFar = 100.0;  // beyond any field and its surround
  prior.prior_x_min_m = start_x < 0 ? -kFar : 0.0;
  prior.prior_x_max_m = start_x < 0 ? 0.0 : kFar;
  prior.prior_y_min_m = -kFar;
  prior.prior_y_max_m = kFar;
}

SymmetryCheck checkSymmetry(const field::DistanceField& field, const PointCloud& points,
                            const Pose2D& pose, double score_ratio = 0.5,
                            const match::MatchParams& params = {}, double min_gap_per_point = 0.002);

}  // namespace pm::msl
