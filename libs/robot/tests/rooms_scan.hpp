#pragma once
// The planar laser's scan at a true pose in pm::sim's rooms world (tests/common/sim_drive.hpp),
// as a robot's laser delivers it: the scans the loop, core and command-replay tests feed.

#include <cmath>
#include <cstdint>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sim/world.hpp"
#include "sim_drive.hpp"

namespace pm::test {

inline sensors::LaserScan roomsScan(const Pose2D& truth, double t, std::uint32_t seed) {
  const sim::ScanParams sp = scanParams(seed);
  const std::vector<double> r = sim::simulateRanges(rooms().world, truth, sp);
  sensors::LaserScan s;
  s.t = t;
  s.angle_start_rad = -0.5 * sp.fov_rad;
  s.angle_step_rad = sp.fov_rad / (sp.beams - 1);
  s.range_max_m = sp.range_max_m;
  for (const double x : r) s.ranges.push_back(std::isfinite(x) ? static_cast<float>(x) : 0.0f);
  return s;
}

}  // namespace pm::test
