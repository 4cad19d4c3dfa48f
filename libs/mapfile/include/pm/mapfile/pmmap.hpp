#pragma once
// The .pmmap file: one map, ready for the matcher (METHOD §1), loaded in one read.
// Byte layout: docs/pmmap-format.md.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pm/field/grid2d.hpp"

namespace pm::mapfile {

constexpr std::uint32_t kFormatVersion = 1;
constexpr std::size_t kHeaderBytes = 96;

// What the map was made from and how. The z fields are carried for the 3D field to come
// (a 2D map has depth 1, origin_z 0 and z_min 0).
struct MapMetadata {
  std::string source;  // e.g. "CARMEN corrected log intel-corrected.log.gz (910 scans)"
  std::vector<std::pair<std::string, std::string>> parameters;  // build parameters, in order
  double origin_z_m = 0.0;
  double z_min_m = 0.0;

  // The value of a parameter, or "" when absent.
  std::string parameter(const std::string& key) const;
};

struct MapData {
  pm::field::OccupancyGrid2D occupancy;  // same geometry as field
  pm::field::GridField2D field;
  MapMetadata meta;
};

// The file's bytes (header, text, cells, occupancy, CRC-32). Throws std::invalid_argument
// when occupancy and field disagree on the geometry.
std::string encodePmMap(const MapData& map);

// Parses bytes produced by encodePmMap. `name` is used in error messages. Wrong magic,
// unknown version, truncated or oversized data, checksum mismatch and inconsistent
// sizes throw pm::io::InputError naming the byte offset and what was expected.
MapData decodePmMap(const std::string& bytes, const std::string& name);

// Atomic write (temporary file, then rename) and one-read load.
void writePmMap(const std::string& path, const MapData& map);
MapData readPmMap(const std::string& path);

// Human-readable summary for `pm-map-build --info`, one "key: value" per line.
std::string describeMap(const MapData& map);

}  // namespace pm::mapfile
