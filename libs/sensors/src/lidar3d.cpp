#include "pm/sensors/lidar3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "pm/common/params.hpp"

namespace pm::sensors {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Pose of b relative to a, applied to a vehicle-frame point: the point measured when the
// vehicle was at b, seen from where it is at a.
struct PlanarMotion {
  float c = 1, s = 0, tx = 0, ty = 0;
};
PlanarMotion motion(const Pose2D& at_ref, const Pose2D& at_point) {
  const Pose2D d = between(at_ref, at_point);
  return {static_cast<float>(std::cos(d.theta)), static_cast<float>(std::sin(d.theta)),
          static_cast<float>(d.x), static_cast<float>(d.y)};
}

// Voxel key of a point: 21 bits per axis (±1048576 voxels), enough for any building.
std::int64_t voxelKey(const Eigen::Vector3f& v, float inv) {
  const auto cell = [inv](float x) {
    return static_cast<std::int64_t>(std::floor(x * inv)) & ((std::int64_t{1} << 21) - 1);
  };
  return (cell(v.x()) << 42) | (cell(v.y()) << 21) | cell(v.z());
}

// One point per voxel (the first of the sweep in it), in voxel order.
PointCloud voxelSelect(const PointCloud& in, double voxel_m) {
  if (voxel_m <= 0.0 || in.cols() == 0) return in;
  const float inv = static_cast<float>(1.0 / voxel_m);
  std::vector<std::pair<std::int64_t, Eigen::Index>> keys(static_cast<std::size_t>(in.cols()));
  for (Eigen::Index i = 0; i < in.cols(); ++i)
    keys[static_cast<std::size_t>(i)] = {voxelKey(in.col(i), inv), i};
  std::sort(keys.begin(), keys.end());  // by voxel, then by place in the sweep
  PointCloud out(3, in.cols());
  Eigen::Index n = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0 && keys[k].first == keys[k - 1].first) continue;
    out.col(n++) = in.col(keys[k].second);
  }
  out.conservativeResize(3, n);
  return out;
}

// Every k-th point (evenly, not truncated) so at most cap remain.
PointCloud thinEvenly(const PointCloud& in, int cap) {
  const auto n = in.cols(), m = static_cast<Eigen::Index>(cap);
  if (n <= m) return in;
  PointCloud out(3, m);
  for (Eigen::Index j = 0; j < m; ++j) out.col(j) = in.col(j * n / m);
  return out;
}

}  // namespace

void Lidar3DParams::validate() const {
  checkRange("z_min_m", z_min_m, -kInf, kInf);
  checkThat(z_max_m == 0.0 || (std::isfinite(z_max_m) && z_max_m > z_min_m), "z_max_m",
            "0 (no upper cut) or a value above z_min_m");
  checkRange("range_min_m", range_min_m, 0.0, 1000.0);
  checkRange("range_max_m", range_max_m, 0.0, 1000.0);
  checkThat(range_max_m > range_min_m, "range_max_m", "a value above range_min_m");
  checkRange("voxel_m", voxel_m, 0.0, 10.0);
  checkRange("max_points", max_points, 1, 1000000);
  checkRange("sweep_period_s", sweep_period_s, 0.0, 1.0);
  checkRange("stamp_at_fraction", stamp_at_fraction, 0.0, 1.0);
}

Pose2D odometryAt(const std::vector<OdometrySample>& s, double t) {
  if (s.size() == 1) return s.front().pose;
  // the pair around t, or the first / last pair outside the samples
  auto hi = std::lower_bound(s.begin(), s.end(), t,
                             [](const OdometrySample& o, double x) { return o.t < x; });
  if (hi == s.begin()) ++hi;
  if (hi == s.end()) --hi;
  const OdometrySample& a = *std::prev(hi);
  const OdometrySample& b = *hi;
  const double span = b.t - a.t;
  const double f = span > 0 ? (t - a.t) / span : 0.0;
  return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
          wrapAngle(a.pose.theta + f * wrapAngle(b.pose.theta - a.pose.theta))};
}

std::vector<float> azimuthTimes(const PointCloud& pts, const Lidar3DParams& p) {
  std::vector<float> dt;
  if (p.sweep_period_s <= 0.0) return dt;
  dt.resize(static_cast<std::size_t>(pts.cols()));
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    double az = std::atan2(-static_cast<double>(pts(1, i)), static_cast<double>(pts(0, i)));
    if (az < 0) az += 2 * kPi;  // clockwise from the x axis, [0, 2 pi)
    dt[static_cast<std::size_t>(i)] =
        static_cast<float>((az / (2 * kPi) - p.stamp_at_fraction) * p.sweep_period_s);
  }
  return dt;
}

PointCloud lidarSweepToPoints(const PointSweep& sw, const Lidar3DParams& p, LidarSweepStats* stats) {
  const Eigen::Index n = sw.points.cols();
  const Eigen::Matrix3f R = sw.sensor_pose.linear().cast<float>();
  const Eigen::Vector3f T = sw.sensor_pose.translation().cast<float>();
  const float r2min = static_cast<float>(p.range_min_m * p.range_min_m);
  const float r2max = static_cast<float>(p.range_max_m * p.range_max_m);
  const float zmin = static_cast<float>(p.z_min_m);
  const float zmax = p.z_max_m > 0 ? static_cast<float>(p.z_max_m) : std::numeric_limits<float>::max();
  const bool timed = sw.dt_s.size() == static_cast<std::size_t>(n);
  const bool deskew = p.deskew && timed && !sw.odometry.empty();
  // the reference: the newest odometry reading (the pose the tracker's step estimates)
  const double t_ref = deskew ? sw.odometry.back().t : sw.t;
  const Pose2D at_ref = deskew ? odometryAt(sw.odometry, t_ref) : Pose2D{};
  PointCloud band(3, n);
  Eigen::Index m = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3f s = sw.points.col(i);
    const float r2 = s.squaredNorm();
    if (!std::isfinite(r2) || r2 < r2min || r2 > r2max) continue;
    Eigen::Vector3f v = R * s + T;
    if (v.z() < zmin || v.z() > zmax) continue;  // z does not move under planar deskew
    if (deskew) {
      const double ti = sw.t + static_cast<double>(sw.dt_s[static_cast<std::size_t>(i)]);
      const PlanarMotion d = motion(at_ref, odometryAt(sw.odometry, ti));
      v = Eigen::Vector3f(d.c * v.x() - d.s * v.y() + d.tx, d.s * v.x() + d.c * v.y() + d.ty, v.z());
    }
    band.col(m++) = v;
  }
  band.conservativeResize(3, m);
  PointCloud voxels = voxelSelect(band, p.voxel_m);
  PointCloud out = thinEvenly(voxels, p.max_points);
  if (stats) *stats = {static_cast<std::size_t>(n), static_cast<std::size_t>(m),
                       static_cast<std::size_t>(voxels.cols()), static_cast<std::size_t>(out.cols()),
                       deskew};
  return out;
}

}  // namespace pm::sensors
