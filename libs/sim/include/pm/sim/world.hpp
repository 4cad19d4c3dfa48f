#pragma once
// A tiny 2D simulator: worlds of wall segments, rasterised into occupancy grids and
// seen by a simulated planar laser. Used by tests, benchmarks and datasets/ generators;
// it shares no code with the matcher so it can serve as ground truth.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::sim {

struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

struct World {
  std::vector<Segment> walls;
  void addPolygon(const std::vector<Eigen::Vector2d>& corners, bool closed = true);
  void addBox(double x0, double y0, double x1, double y1) {
    addPolygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
  }
  // Distance from a point to the nearest wall.
  double clearance(const Eigen::Vector2d& p) const;
  // Axis-aligned bounds of all walls.
  void bounds(Eigen::Vector2d* lo, Eigen::Vector2d* hi) const;
};

// A 12 x 8 m room with inner walls, a slanted wall and pillars: several directions,
// so every pose component is observable.
World roomsWorld();
// A random pose in the rooms world at least `clearance_m` from every wall and outside
// the pillars, drawn with the given generator (tests pass seeded generators).
template <class Rng>
Pose2D randomRoomsPose(const World& w, Rng& rng, double clearance_m = 0.4);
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
Pose2D randomRoomsPose(const World& w, Rng& rng, double clearance_m) {
  for (;;) {
    const double x = 0.5 + 11.0 * (static_cast<double>(rng() - Rng::min()) / (Rng::max() - Rng::min()));
    const double y = 0.5 + 7.0 * (static_cast<double>(rng() - Rng::min()) / (Rng::max() - Rng::min()));
    const double a = kPi * (2.0 * (static_cast<double>(rng() - Rng::min()) / (Rng::max() - Rng::min())) - 1.0);
    const bool in_pillar = (x > 5.9 && x < 6.5 && y > 1.4 && y < 2.0) ||
                           (x > 1.9 && x < 2.4 && y > 5.9 && y < 6.4);
    if (!in_pillar && w.clearance({x, y}) >= clearance_m) return {x, y, a};
  }
}

}  // namespace pm::sim
