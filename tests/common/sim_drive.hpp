#pragma once
// A robot driving a loop through pm::sim's rooms world: true poses, drifting odometry,
// simulated scans and a simulated compass, for the synthetic tests of libs/global and
// libs/localize.

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/sim/world.hpp"

namespace pm::test {

struct DriveStep {
  double t = 0.0;
  Pose2D truth;
  Pose2D odometry;  // cumulative, in its own frame, with drift
};

// The loop never crosses a wall (doors at x = 4, y in (3, 5) and at y = 4.5, x in (10, 12)).
inline std::vector<Eigen::Vector2d> roomsLoop() {
  return {{1.5, 1.5}, {3.0, 4.0},  {6.0, 4.0},  {9.0, 3.0}, {11.0, 3.5}, {11.0, 6.5},
          {9.0, 6.5}, {11.0, 6.5}, {11.0, 3.5}, {6.0, 3.0}, {3.0, 4.0},  {1.5, 6.5}};
}

// `steps` cycles of 0.1 s at up to 0.05 m per step, looping over the waypoints; odometry
// with a 2 % scale error, 1 deg/m heading drift and a little noise (seeded).
inline std::vector<DriveStep> drive(std::size_t steps, std::uint32_t seed) {
  const std::vector<Eigen::Vector2d> way = roomsLoop();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Pose2D truth{way[0].x(), way[0].y(),
               std::atan2(way[1].y() - way[0].y(), way[1].x() - way[0].x())};
  Pose2D odom{0.0, 0.0, 0.0};
  std::vector<DriveStep> out;
  std::size_t w = 1;
  for (std::size_t k = 0; k < steps; ++k) {
    const Eigen::Vector2d to = way[w] - Eigen::Vector2d(truth.x, truth.y);
    if (to.norm() < 0.1) {
      w = (w + 1) % way.size();
      continue;
    }
    const double dth = std::clamp(wrapAngle(std::atan2(to.y(), to.x()) - truth.theta), -0.15, 0.15);
    // Turn on the spot first when the waypoint is far off the heading.
    const double d = std::abs(dth) >= 0.15 ? 0.0 : std::min(0.05, to.norm());
    truth.theta = wrapAngle(truth.theta + dth);
    truth.x += d * std::cos(truth.theta);
    truth.y += d * std::sin(truth.theta);
    const double od = d * 1.02 + 0.001 * n(rng);
    const double oth = dth + deg2rad(1.0) * d + 0.001 * n(rng);
    odom.theta = wrapAngle(odom.theta + oth);
    odom.x += od * std::cos(odom.theta);
    odom.y += od * std::sin(odom.theta);
    out.push_back({0.1 * static_cast<double>(out.size()), truth, odom});
  }
  return out;
}

// The rooms world as a map built from scans would have it: occupied walls, free inside the
// outer box, unknown outside it.
inline field::OccupancyGrid2D roomsMap(const sim::World& world, double resolution = 0.05) {
  field::OccupancyGrid2D occ = sim::rasterize(world, resolution, 1.0);
  const field::GridGeometry2D& g = occ.geometry;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const double x = g.cellCenterX(ix), y = g.cellCenterY(iy);
      auto& c = occ.state[g.index(ix, iy)];
      if (c == field::kFree && !(x > 0.0 && x < 12.0 && y > 0.0 && y < 8.0)) c = field::kUnknown;
    }
  }
  return occ;
}

inline sim::ScanParams scanParams(std::uint32_t seed) {
  sim::ScanParams sp;
  sp.beams = 181;
  sp.range_noise_sigma_m = 0.01;
  sp.seed = seed;
  return sp;
}

// The rooms world, its map and field, and the loop of 4000 steps (seed 5) the tests drive.
struct Rooms {
  sim::World world = sim::roomsWorld();
  field::OccupancyGrid2D occ = roomsMap(world);
  field::GridField2D field = field::GridField2D::build(occ, {2.0});
};

inline const Rooms& rooms() {
  static const Rooms r;
  return r;
}

inline const std::vector<DriveStep>& path() {
  static const std::vector<DriveStep> p = drive(4000, 5);
  return p;
}

inline double positionError(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
inline double headingErrorDeg(const Pose2D& a, const Pose2D& b) {
  return std::abs(rad2deg(wrapAngle(a.theta - b.theta)));
}

// The compass a test feeds: the true heading plus a bias and N(0, 5 deg); none at all when
// `bias` is empty.
struct Compass {
  std::optional<double> bias;
  std::mt19937 rng{3};
  std::normal_distribution<double> n{0.0, deg2rad(5.0)};
  std::optional<double> read(const Pose2D& truth) {
    if (!bias) return {};
    return wrapAngle(truth.theta + *bias + n(rng));
  }
};

}  // namespace pm::test
