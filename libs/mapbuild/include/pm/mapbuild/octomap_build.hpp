#pragma once
// OctoMap (.bt / .ot) -> the tilting laser's 3D field (METHOD §1, §5) plus the planar
// free-space grid global localisation seeds on (METHOD §4). docs/robvigil.md.

#include <limits>
#include <string>

#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {

struct BuildParams;

struct OctoMapParams {
  // The band of the building kept for matching: occupied voxels whose centre is in
  // [z_min, z_max] (METHOD §1: the static part above people's heads).
  double z_min_m = 1.8;
  double z_max_m = std::numeric_limits<double>::quiet_NaN();  // NaN = top of the map
  // The planar free-space grid: a column is occupied where an occupied voxel lies in the
  // robot's body slice [robot_z_min, robot_z_max] (map frame; above the floor, up to the
  // robot's height), free where the slice is known free, unknown otherwise; free cells
  // closer than robot_radius to an occupied one become unknown (no hypothesis there).
  double robot_z_min_m = 0.1;
  double robot_z_max_m = 1.2;
  double robot_radius_m = 0.3;
};

// How the OctoMap is read. Stream (the default): the file's node stream walked leaf by
// leaf (octree_stream.hpp), no tree in memory, for .bt and .ot alike. Library: the OctoMap
// library's OcTree (readBinary, or AbstractOcTree::read for .ot), the stream's test oracle
// (the same field byte for byte).
enum class OctoMapReader { Stream, Library };

// Reads the OctoMap after checking its structure byte by byte (a truncated or corrupt
// file is an InputError naming the byte), keeps the band, builds the 3D field. No
// occupied voxel in the band, or no free column, is an InputError; a field above
// params.max_memory_mb a MemoryLimitError saying how much it would need.
pm::mapfile::MapData buildOctoMap(const std::string& path, const BuildParams& params,
                                  OctoMapReader reader = OctoMapReader::Stream);

// Bytes the 3D build needs at its peak for a grid of this size (the field, the planar
// grids, the occupied-voxel list), without an OctoMap library tree (only the Library
// reader holds one).
double estimatedOctoMapBuildBytes(std::size_t cells3d, std::size_t cells2d,
                                  std::size_t occupied_voxels);

}  // namespace pm::mapbuild
