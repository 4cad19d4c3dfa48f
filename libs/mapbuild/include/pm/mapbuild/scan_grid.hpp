#pragma once
// An occupancy grid from range scans taken at known (SLAM-corrected) laser poses:
// each beam clears the cells it crosses and marks the cell it ends in; a cell is
// occupied when enough of the beams that reached it ended there. In memory only.

#include <cstddef>
#include <functional>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::mapbuild {

struct RangeScan {
  pm::Pose2D laser_pose;  // world pose of the laser
  double angle_start_rad = 0.0;
  double angle_step_rad = 0.0;
  double range_max_m = 0.0;  // the sensor's "no return" value
  std::vector<float> ranges;
};

struct ScanGridParams {
  // Returns at or beyond this (or within 1 cm of the sensor's range_max_m) are "no
  // return": they clear free_range_m along the beam and mark nothing.
  double max_range_m = 40.0;
  double free_range_m = 5.0;
  double min_range_m = 0.05;  // shorter returns are sensor noise
  // Occupied when hits / (hits + misses) >= occupied_ratio and hits >= min_hits: walls
  // are crossed by grazing beams of other scans, so a plain majority would erase them.
  double occupied_ratio = 0.25;
  int min_hits = 1;
  double margin_m = 1.0;  // free border around everything the scans reached
};

// Bounding grid of every beam end (hits and cleared max-range beams) and laser
// position, plus the margin, aligned to multiples of the resolution.
pm::field::GridGeometry2D scanGridGeometry(const std::vector<RangeScan>& scans,
                                           double resolution, const ScanGridParams& params);

// progress(done, total) is called per scan when given.
pm::field::OccupancyGrid2D occupancyFromScans(
    const std::vector<RangeScan>& scans, const pm::field::GridGeometry2D& geometry,
    const ScanGridParams& params,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace pm::mapbuild
