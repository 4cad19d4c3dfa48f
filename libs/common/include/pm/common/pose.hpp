#pragma once
// Small value types shared by every stage: the vehicle pose and point sets.

#include <Eigen/Core>
#include <cmath>

namespace pm {

constexpr double kPi = 3.14159265358979323846;

inline double deg2rad(double deg) { return deg * kPi / 180.0; }
inline double rad2deg(double rad) { return rad * 180.0 / kPi; }

// METHOD: angles are radians inside the code, wrapped to (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Vehicle pose X = (x, y, theta) in the world (map) frame.
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Eigen::Vector3d vec() const { return {x, y, theta}; }
  static Pose2D fromVec(const Eigen::Vector3d& v) { return {v.x(), v.y(), wrapAngle(v.z())}; }
};

// a (+) b: the pose b, given in a's frame, expressed in a's parent frame.
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

// The pose b in a's frame: the inverse of compose, compose(a, between(a, b)) == b.
inline Pose2D between(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(b.theta - a.theta)};
}

// The inverse pose: compose(p, inverse(p)) is the identity.
inline Pose2D inverse(const Pose2D& p) { return between(p, Pose2D{}); }

// Points in the vehicle frame, one column (u, v, w) per point; w = 0 for 2D sensors.
using PointCloud = Eigen::Matrix3Xf;

}  // namespace pm
