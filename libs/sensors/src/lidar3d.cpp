#include "pm/sensors/lidar3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include <Eigen/Eigenvalues>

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

// One point per voxel (the first of the sweep in it), in voxel order: the high points'
// voxels (z >= high_z, of high_voxel) first, then the others' (of voxel); *n_high gets how
// many of the first kind there are. high_z <= 0: one grid of voxel for all.
PointCloud voxelSelect(const PointCloud& in, double voxel, double high_z, double high_voxel,
                       Eigen::Index* n_high) {
  *n_high = 0;
  const bool split = high_z > 0.0;
  if (in.cols() == 0 || (!split && voxel <= 0.0)) return in;
  // (low?, voxel key, place in the sweep): a voxel size of 0 keys each point by its place
  struct Key {
    bool low;
    std::int64_t voxel;
    Eigen::Index i;
    bool operator<(const Key& o) const { return std::tie(low, voxel, i) < std::tie(o.low, o.voxel, o.i); }
  };
  const float zh = split ? static_cast<float>(high_z) : std::numeric_limits<float>::max();
  const auto inverse = [](double v) { return v > 0.0 ? static_cast<float>(1.0 / v) : 0.0f; };
  const float inv_low = inverse(voxel), inv_high = inverse(high_voxel);
  std::vector<Key> keys(static_cast<std::size_t>(in.cols()));
  for (Eigen::Index i = 0; i < in.cols(); ++i) {
    const bool low = in(2, i) < zh;
    const float inv = low ? inv_low : inv_high;
    keys[static_cast<std::size_t>(i)] = {low, inv > 0.0f ? voxelKey(in.col(i), inv) : i, i};
  }
  std::sort(keys.begin(), keys.end());  // high first, by voxel, then by place in the sweep
  PointCloud out(3, in.cols());
  Eigen::Index n = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0 && keys[k].low == keys[k - 1].low && keys[k].voxel == keys[k - 1].voxel) continue;
    if (!keys[k].low) ++*n_high;
    out.col(n++) = in.col(keys[k].i);
  }
  out.conservativeResize(3, n);
  return out;
}

// Every k-th point (evenly, not truncated) so at most cap remain.
PointCloud thinEvenly(const PointCloud& in, Eigen::Index cap) {
  const auto n = in.cols();
  if (n <= cap) return in;
  PointCloud out(3, cap);
  for (Eigen::Index j = 0; j < cap; ++j) out.col(j) = in.col(j * n / cap);
  return out;
}

// The budget filled with the first n_high points first (each part thinned evenly): with
// n_high = 0, the whole cloud thinned evenly as before.
PointCloud thinPreferring(const PointCloud& in, Eigen::Index n_high, int cap) {
  const auto m = static_cast<Eigen::Index>(cap);
  if (in.cols() <= m) return in;
  if (n_high == 0) return thinEvenly(in, m);
  const PointCloud high = thinEvenly(in.leftCols(n_high), m);
  const PointCloud low = thinEvenly(in.rightCols(in.cols() - n_high), m - high.cols());
  PointCloud out(3, high.cols() + low.cols());
  out << high, low;
  return out;
}

// Normal-space sampling (Rusinkiewicz and Levoy, "Efficient variants of the ICP
// algorithm", 2001): each point's group by its surface's normal, from the principal axes
// of the points in its cell of cell_m: 0..bins-1 the normal's horizontal direction (mod
// 180 deg: a wall and the one facing it constrain the same axis), bins when the cell holds
// no surface (fewer than 5 points, or a line: one ring of the lidar), bins + 1 a
// horizontal surface (the ceiling: it constrains neither x, y nor the heading).
std::vector<int> normalGroups(const PointCloud& pts, double cell_m, int bins) {
  struct Sums {
    int n = 0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  };
  const float inv = static_cast<float>(1.0 / cell_m);
  std::vector<std::int64_t> key(static_cast<std::size_t>(pts.cols()));
  std::unordered_map<std::int64_t, Sums> cells;
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    key[static_cast<std::size_t>(i)] = voxelKey(pts.col(i), inv);
    Sums& c = cells[key[static_cast<std::size_t>(i)]];
    const Eigen::Vector3d v = pts.col(i).cast<double>();
    ++c.n;
    c.s += v;
    c.ss += v * v.transpose();
  }
  std::unordered_map<std::int64_t, int> group;
  for (const auto& [k, c] : cells) {
    int g = bins;
    if (c.n >= 5) {
      const Eigen::Vector3d mean = c.s / c.n;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c.ss / c.n - mean * mean.transpose());
      const Eigen::Vector3d ev = es.eigenvalues();  // ascending
      const Eigen::Vector3d normal = es.eigenvectors().col(0);
      if (ev(1) > 0.05 * ev(2) && std::abs(normal.z()) > 0.8) g = bins + 1;
      if (ev(1) > 0.05 * ev(2) && std::abs(normal.z()) <= 0.8) {
        double a = std::atan2(normal.y(), normal.x());
        if (a < 0) a += kPi;
        g = std::min(bins - 1, static_cast<int>(a / kPi * bins));
      }
    }
    group[k] = g;
  }
  std::vector<int> out(key.size());
  for (std::size_t i = 0; i < key.size(); ++i) out[i] = group[key[i]];
  return out;
}

// The budget shared evenly among the groups 0..bins (water-filling: a group with fewer
// points than its share gives the rest to the others), each group's points taken evenly
// in their order; what is left goes to the horizontal surfaces (group bins + 1).
PointCloud thinByNormals(const PointCloud& in, const std::vector<int>& groups, int bins, int cap) {
  const auto m = static_cast<Eigen::Index>(cap);
  if (in.cols() <= m) return in;
  std::vector<std::vector<Eigen::Index>> members(static_cast<std::size_t>(bins) + 2);
  for (Eigen::Index i = 0; i < in.cols(); ++i) members[static_cast<std::size_t>(groups[static_cast<std::size_t>(i)])].push_back(i);
  std::vector<std::size_t> order(static_cast<std::size_t>(bins) + 1);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return members[a].size() < members[b].size(); });
  std::vector<std::size_t> take(members.size(), 0);
  std::size_t left = static_cast<std::size_t>(m), groups_left = order.size();
  for (const std::size_t g : order) {
    take[g] = std::min(members[g].size(), left / groups_left--);
    left -= take[g];
  }
  take.back() = std::min(members.back().size(), left);
  PointCloud out(3, m);
  Eigen::Index n = 0;
  for (std::size_t g = 0; g < members.size(); ++g) {
    const std::size_t size = members[g].size();
    for (std::size_t j = 0; j < take[g]; ++j) out.col(n++) = in.col(members[g][j * size / take[g]]);
  }
  out.conservativeResize(3, n);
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
  checkThat(high_z_m == 0.0 || (std::isfinite(high_z_m) && high_z_m > z_min_m), "high_z_m",
            "0 (no preference) or a height above z_min_m");
  checkRange("high_voxel_m", high_voxel_m, 0.0, 10.0);
  checkRange("normal_bins", normal_bins, 0, 36);
  checkThat(std::isfinite(normal_cell_m) && normal_cell_m > 0.0 && normal_cell_m <= 10.0, "normal_cell_m",
            "a cell size in (0, 10] m");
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
  Eigen::Index n_high = 0;
  const PointCloud voxels = voxelSelect(band, p.voxel_m, p.high_z_m, p.high_voxel_m, &n_high);
  PointCloud out = p.normal_bins > 0
                       ? thinByNormals(voxels, normalGroups(voxels, p.normal_cell_m, p.normal_bins),
                                       p.normal_bins, p.max_points)
                       : thinPreferring(voxels, n_high, p.max_points);
  if (stats) *stats = {static_cast<std::size_t>(n), static_cast<std::size_t>(m),
                       static_cast<std::size_t>(voxels.cols()), static_cast<std::size_t>(out.cols()),
                       deskew};
  return out;
}

}  // namespace pm::sensors
