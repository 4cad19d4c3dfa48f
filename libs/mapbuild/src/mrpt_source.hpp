#pragma once
// MRPT map files -> OccupancyGrid2D. MRPT stays inside this file pair.

#include <string>

#include "pm/field/grid2d.hpp"

namespace pm::mapbuild {

struct ProbabilityThresholds {
  double occupied = 0.65;  // occupancy probability above: occupied
  double free = 0.196;     // below: free; between: unknown
};

// .gridmap(.gz): a serialized COccupancyGridMap2D.
pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& thresholds);

// .simplemap(.gz): keyframes (pose + sensory frame) inserted into a fresh
// COccupancyGridMap2D at `resolution`. keyframes is set to the keyframe count.
pm::field::OccupancyGrid2D loadMrptSimpleMap(const std::string& path, double resolution,
                                             const ProbabilityThresholds& thresholds,
                                             std::size_t* keyframes);

}  // namespace pm::mapbuild
