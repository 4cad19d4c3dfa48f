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

// Points in the vehicle frame, one column (u, v, w) per point; w = 0 for 2D sensors.
using PointCloud = Eigen::Matrix3Xf;

}  // namespace pm
