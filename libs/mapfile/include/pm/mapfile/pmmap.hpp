#pragma once
// The .pmmap file: one map, ready for the matcher (METHOD §1). Version 3 (a 2D field in
// sparse blocks) is mapped into memory, not read; versions 1 and 2 are loaded in one
// read. Byte layout: docs/pmmap-format.md.

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/field/grid3d.hpp"

namespace pm::mapfile {

// Version 2 adds 3D maps (4-byte quantised cells, a planar free-space grid beside them);
// its 2D layout is version 1's, and version-1 files are still read. Version 3 holds a
// 2D field in sparse blocks (pm::field::FieldLayout::kBlocks4) laid out for mmap: the
// blocks page-aligned, their index, a CRC-32 per block. A kBlocks4 map is written as
// version 3; a dense 2D map and a 3D map are still written as version 2.
constexpr std::uint32_t kFormatVersion = 3;
constexpr std::uint32_t kDenseFormatVersion = 2;
constexpr std::uint32_t kOldestReadableVersion = 1;
constexpr std::size_t kHeaderBytes = 96;

// What the map was made from and how. A 2D map has origin_z 0 and z_min 0; a 3D map's
// origin_z is the bottom of its band and z_min the band's lower limit (METHOD §1).
struct MapMetadata {
  std::string source;  // e.g. "CARMEN corrected log intel-corrected.log.gz (910 scans)"
  std::vector<std::pair<std::string, std::string>> parameters;  // build parameters, in order
  double origin_z_m = 0.0;
  double z_min_m = 0.0;

  // The value of a parameter, or "" when absent.
  std::string parameter(const std::string& key) const;
};

// A 2D map fills `field`; a 3D map fills `field3d` and leaves `field` empty. Either way
// `occupancy` is the planar grid global localisation seeds on (METHOD §4): in 3D the free
// space at the robot's height, on the field's x/y grid. Code that only matches asks for
// matchField() and works on both.
struct MapData {
  pm::field::OccupancyGrid2D occupancy;
  pm::field::GridField2D field;
  pm::field::GridField3D field3d;
  MapMetadata meta;

  bool is3D() const { return !field3d.empty(); }
  const pm::field::DistanceField& matchField() const {
    return is3D() ? static_cast<const pm::field::DistanceField&>(field3d) : field;
  }
  float dMax() const { return matchField().dMax(); }
  // Set by readPmMap with check_blocks = false on a version-3 file: checks the blocks'
  // CRC-32s then (throws pm::io::InputError naming the first bad block). Empty otherwise.
  std::function<void()> deferred_block_check;
};

struct ReadOptions {
  // Version 3: check every block's CRC-32 while loading (true), or leave it to
  // MapData::deferred_block_check so that matching starts at once (false). The header,
  // the text, the block index and the occupancy are always checked before use.
  bool check_blocks = true;
};

// The file's bytes (header, text, cells, occupancy, CRC-32). Throws std::invalid_argument
// when occupancy and field disagree on the geometry.
// with_cells = false leaves the cell array out (what the streaming writer uses for the
// header and text; not a valid file on its own).
std::string encodePmMap(const MapData& map, bool with_cells = true);

// Parses bytes produced by encodePmMap. `name` is used in error messages. Wrong magic,
// unknown version, truncated or oversized data, checksum mismatch and inconsistent
// sizes throw pm::io::InputError naming the byte offset and what was expected.
MapData decodePmMap(const std::string& bytes, const std::string& name);

// Atomic write (temporary file, then rename) and load: the header is peeked, then the
// whole file is read once into an aligned buffer that the field's cells then live in
// (no second copy of the cells).
void writePmMap(const std::string& path, const MapData& map);
MapData readPmMap(const std::string& path, const ReadOptions& options = {});

// A 2D map for pictures: the map itself when it is 2D; for a 3D map the field's slice at
// height z (the paper's Fig. 8 at 1.8 m) with the cells the slice cuts through an
// obstacle marked occupied and the rest taken from the planar free-space grid.
MapData planarView(const MapData& map, double z);

// Human-readable summary for `pm-map-build --info`, one "key: value" per line.
std::string describeMap(const MapData& map);

}  // namespace pm::mapfile
