#pragma once
// MRPT map files -> OccupancyGrid2D (gridmaps) or range scans (simplemaps). MRPT stays
// inside this file pair.

#include <string>

#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/mapbuild/scan_grid.hpp"

namespace pm::mapbuild {

struct ProbabilityThresholds {
  double occupied = 0.65;  // occupancy probability above: occupied
  double free = 0.196;     // below: free; between: unknown
};

// .gridmap(.gz): a serialized COccupancyGridMap2D.
pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& thresholds);

// .simplemap(.gz): the keyframes' 2D laser scans at their laser poses (keyframe pose +
// sensorPose), for the same occupancy rule as a CARMEN log's (scan_grid.hpp).
// keyframes, when given, is set to the keyframe count.
std::vector<RangeScan> loadMrptSimpleMapScans(const std::string& path,
                                              std::size_t* keyframes = nullptr);

}  // namespace pm::mapbuild
