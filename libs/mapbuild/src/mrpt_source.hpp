#pragma once
// MRPT map files -> OccupancyGrid2D (gridmaps) or range scans (simplemaps). MRPT stays
// inside this file pair.

#include <functional>
#include <string>

#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/mapbuild/scan_grid.hpp"

namespace pm::mapbuild {

struct ProbabilityThresholds {
  double occupied = 0.65;  // occupancy probability above: occupied
  double free = 0.196;     // below: free; between: unknown
};

// Called with the grid MRPT is about to allocate, before it does (it throws to refuse:
// build.cpp's checkMemory). bytes_per_cell is MRPT's own cell storage.
using GridCheck =
    std::function<void(const pm::field::GridGeometry2D& g, double mrpt_bytes_per_cell)>;

// .gridmap(.gz): a serialized COccupancyGridMap2D. The grid size is read from the
// object's header and checked before MRPT deserialises (and allocates) the cells.
pm::field::OccupancyGrid2D loadMrptGridMap(const std::string& path,
                                           const ProbabilityThresholds& thresholds,
                                           const GridCheck& check = {});

// .simplemap(.gz): the keyframes' 2D laser scans at their laser poses (keyframe pose +
// sensorPose), for the same occupancy rule as a CARMEN log's (scan_grid.hpp).
// keyframes, when given, is set to the keyframe count.
std::vector<RangeScan> loadMrptSimpleMapScans(const std::string& path,
                                              std::size_t* keyframes = nullptr);

// The size in the header of a serialized COccupancyGridMap2D (plain or gzip), if it
// can be read and is self-consistent (cells x resolution = the stored extent).
bool peekMrptGridGeometry(const std::string& path, pm::field::GridGeometry2D* g,
                          double* bytes_per_cell);

}  // namespace pm::mapbuild
