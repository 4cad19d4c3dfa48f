#include "pm/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pm::sim {

void World::addPolygon(const std::vector<Eigen::Vector2d>& c, bool closed) {
  for (std::size_t i = 0; i + 1 < c.size(); ++i) walls.push_back({c[i], c[i + 1]});
  if (closed && c.size() > 2) walls.push_back({c.back(), c.front()});
}

void World::bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const {
  *lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (const Segment& s : walls) {
    *lo = lo->cwiseMin(s.a).cwiseMin(s.b);
    *hi = hi->cwiseMax(s.a).cwiseMax(s.b);
  }
}

double World::clearance(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : walls) {
    const Eigen::Vector2d e = s.b - s.a;
    const double t = std::clamp((p - s.a).dot(e) / std::max(e.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (s.a + t * e - p).norm());
  }
  return best;
}

World roomsWorld() {
  World w;
  w.addBox(0.0, 0.0, 12.0, 8.0);
  w.walls.push_back({{4.0, 0.0}, {4.0, 3.0}});
  w.walls.push_back({{4.0, 5.0}, {4.0, 8.0}});
  w.walls.push_back({{8.0, 8.0}, {8.0, 4.5}});
  w.walls.push_back({{8.0, 4.5}, {10.0, 4.5}});
  w.walls.push_back({{9.0, 0.0}, {12.0, 2.2}});  // slanted
  w.addBox(6.0, 1.5, 6.4, 1.9, true);  // pillars
  w.addBox(2.0, 6.0, 2.3, 6.3, true);
  return w;
}

World corridorWorld(double length_m, double width_m) {
  World w;
  w.walls.push_back({{0.0, 0.0}, {length_m, 0.0}});
  w.walls.push_back({{0.0, width_m}, {length_m, width_m}});
  return w;
}

field::OccupancyGrid2D rasterize(const World& world, double res, double margin_m) {
  Eigen::Vector2d lo, hi;
  world.bounds(&lo, &hi);
  field::GridGeometry2D g;
  g.resolution = res;
  // Cell centres sit on multiples of the resolution, so walls drawn on such lines are
  // represented without the half-cell bias of a wall on a cell boundary.
  g.origin_x = std::floor((lo.x() - margin_m) / res) * res - 0.5 * res;
  g.origin_y = std::floor((lo.y() - margin_m) / res) * res - 0.5 * res;
  g.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin_m) / res));
  g.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin_m) / res));
  field::OccupancyGrid2D occ(g, field::kFree);
  for (const Segment& s : world.walls) {
    const double len = (s.b - s.a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (res * 0.25))));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = s.a + (s.b - s.a) * (static_cast<double>(k) / steps);
      const int ix = static_cast<int>(std::floor((p.x() - g.origin_x) / res));
      const int iy = static_cast<int>(std::floor((p.y() - g.origin_y) / res));
      if (ix >= 0 && iy >= 0 && ix < g.width && iy < g.height) {
        occ.state[g.index(ix, iy)] = field::kOccupied;
      }
    }
  }
  return occ;
}

std::vector<double> simulateRanges(const World& world, const Pose2D& pose,
                                   const ScanParams& p) {
  std::vector<double> ranges(static_cast<std::size_t>(p.beams));
  std::mt19937 rng(p.seed);
  std::normal_distribution<double> noise(0.0, p.range_noise_sigma_m);
  const Eigen::Vector2d o(pose.x, pose.y);
  for (int i = 0; i < p.beams; ++i) {
    const double a = pose.theta - p.fov_rad / 2 + p.fov_rad * i / std::max(p.beams - 1, 1);
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : world.walls) {
      // Solve o + t dir = a + u (b - a), t > 0, u in [0, 1].
      const Eigen::Vector2d e = s.b - s.a;
      const double den = dir.x() * (-e.y()) - dir.y() * (-e.x());
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d r = s.a - o;
      const double t = (r.x() * (-e.y()) - r.y() * (-e.x())) / den;
      const double u = (dir.x() * r.y() - dir.y() * r.x()) / den;
      if (t > 1e-9 && u >= 0.0 && u <= 1.0 && t < best) best = t;
    }
    if (best <= p.range_max_m && p.range_noise_sigma_m > 0) best += noise(rng);
    ranges[static_cast<std::size_t>(i)] = best <= p.range_max_m ? best : INFINITY;
  }
  return ranges;
}

PointCloud simulateScan(const World& world, const Pose2D& pose, const ScanParams& p) {
  const std::vector<double> r = simulateRanges(world, pose, p);
  PointCloud pts(3, static_cast<Eigen::Index>(r.size()));
  Eigen::Index k = 0;
  for (int i = 0; i < p.beams; ++i) {
    if (!std::isfinite(r[static_cast<std::size_t>(i)])) continue;
    const double a = -p.fov_rad / 2 + p.fov_rad * i / std::max(p.beams - 1, 1);
    pts.col(k++) = Eigen::Vector3f(static_cast<float>(r[i] * std::cos(a)),
                                   static_cast<float>(r[i] * std::sin(a)), 0.0f);
  }
  pts.conservativeResize(3, k);
  return pts;
}

}  // namespace pm::sim
