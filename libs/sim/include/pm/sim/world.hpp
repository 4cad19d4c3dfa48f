#pragma once
// A tiny 2D simulator: worlds of wall segments, rasterised into occupancy grids and
// seen by a simulated planar laser. Used by tests, benchmarks and datasets/ generators;
// it shares no code with the matcher so it can serve as ground truth.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::sim {

struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

struct Box {
  double x0, y0, x1, y1;
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1;
  }
};

struct World {
  std::vector<Segment> walls;
  std::vector<Box> solids;  // boxes with no free space inside (pillars), for pose sampling
  void addPolygon(const std::vector<Eigen::Vector2d>& corners, bool closed = true);
  // The four walls of a box; a solid one (a pillar) also counts as occupied inside.
  void addBox(double x0, double y0, double x1, double y1, bool solid = false) {
    addPolygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
    if (solid) solids.push_back({x0, y0, x1, y1});
  }
  // Distance from a point to the nearest wall.
  double clearance(const Eigen::Vector2d& p) const;
  // Axis-aligned bounds of all walls.
  void bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const;
};

// A 12 x 8 m room with inner walls, a slanted wall and pillars: several directions,
// so every pose component is observable.
World roomsWorld();
// A random pose within the world's bounds, at least `clearance_m` from every wall and
// outside every solid, drawn with the given generator (tests pass seeded generators).
template <class Rng>
Pose2D randomFreePose(const World& w, Rng& rng, double clearance_m = 0.4);
// A straight corridor of the given length and width (both ends far out of laser range).
World corridorWorld(double length_m, double width_m);

// Occupied wherever a wall passes through a cell; every other cell inside the grid free.
// The grid covers the world's bounds plus `margin_m`; cell centres are on multiples of
// the resolution.
field::OccupancyGrid2D rasterize(const World& world, double resolution_m, double margin_m);

struct ScanParams {
  int beams = 361;
  double fov_rad = kPi;           // centred on the sensor's x axis
  double range_max_m = 30.0;
  double range_noise_sigma_m = 0.0;
  std::uint32_t seed = 1;
};

// Points of one simulated scan in the vehicle frame (sensor at the vehicle origin),
// returns with no echo within range_max are dropped.
PointCloud simulateScan(const World& world, const Pose2D& pose, const ScanParams& params);

// Ranges only (infinity = no echo), beam i at -fov/2 + i*fov/(beams-1).
std::vector<double> simulateRanges(const World& world, const Pose2D& pose,
                                   const ScanParams& params);

template <class Rng>
Pose2D randomFreePose(const World& w, Rng& rng, double clearance_m) {
  Eigen::Vector2d lo, hi;
  w.bounds(&lo, &hi);
  lo.array() += 0.5;
  hi.array() -= 0.5;
  const auto unit = [&rng] {
    return static_cast<double>(rng() - Rng::min()) / static_cast<double>(Rng::max() - Rng::min());
  };
  for (;;) {
    const double x = lo.x() + (hi.x() - lo.x()) * unit();
    const double y = lo.y() + (hi.y() - lo.y()) * unit();
    const double a = kPi * (2.0 * unit() - 1.0);
    const Eigen::Vector2d p(x, y);
    const bool in_solid = std::any_of(w.solids.begin(), w.solids.end(),
                                      [&](const Box& b) { return b.contains(p); });
    if (!in_solid && w.clearance(p) >= clearance_m) return {x, y, a};
  }
}

}  // namespace pm::sim
