#pragma once
// Map source (chosen by file extension) -> OccupancyGrid2D -> GridField2D (METHOD §1),
// or for an OctoMap the band above z_min -> GridField3D (octomap_build.hpp), both in
// one .pmmap. docs/map-build.md, docs/robvigil.md.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/mapbuild/octomap_build.hpp"
#include "pm/mapbuild/scan_grid.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::mapbuild {

enum class SourceKind {
  kMrptSimpleMap,  // .simplemap, .simplemap.gz
  kMrptGridMap,    // .gridmap, .gridmap.gz
  kRosYaml,        // .yaml, .yml (+ the image it names)
  kImage,          // .png, .pgm (needs --resolution)
  kCarmenLog,      // .log, .clf, and other .gz / .bz2
  kMslField,       // .ini (configs/msl-field-*.ini)
  kOctoMap,        // .bt, .ot: the tilting laser's 3D field (octomap_build.hpp)
};

// Throws pm::io::InputError for an extension none of the sources takes.
SourceKind sourceKindOf(const std::string& path);
const char* sourceKindName(SourceKind kind);
// The input types, one per line, for --help.
std::string inputTypesHelp();

struct BuildParams {
  // Cell size. 0 = the source's own (yaml, gridmap, MSL ini) or 0.05 m (logs,
  // simplemaps); a plain image requires it. A grid source given a different value is
  // resampled.
  double resolution_m = 0.0;
  bool origin_given = false;  // plain images only: world position of the lower-left corner
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double d_max_m = 2.0;  // METHOD §1: >= Lc
  // How a 2D field keeps its cells (pm::field::FieldLayout; docs/performance.md
  // "Scaling"); empty = by the map's size (layoutFor). An OctoMap's 3D field is always
  // 4-byte voxels.
  std::optional<pm::field::FieldLayout> field_layout;
  double max_memory_mb = 2048.0;
  double occupied_thresh = 0.65;  // MRPT grids: occupancy probability thresholds
  double free_thresh = 0.196;
  ScanGridParams scans;  // CARMEN logs
  OctoMapParams octomap;  // OctoMaps: band and robot body slice
};

// The map would not fit the memory limit; the message says how much it needs.
class MemoryLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bytes a build of this many cells needs at its peak (occupancy, field, EDT scratch,
// encoded file), plus extra_bytes_per_cell for source-specific buffers.
double estimatedBuildBytes(std::size_t cells, double extra_bytes_per_cell = 0.0,
                           pm::field::FieldLayout layout = pm::field::FieldLayout::kDense16);

// The layout a build of `cells` cells gets: params.field_layout when given, else the dense
// cells while they take at most kAutoDenseMaxMb (every Radish building, a 140 x 140 m
// floor at 0.05 m: exact cells, memory no concern) and the sparse quantised blocks above
// (a campus, a logistics hall: docs/performance.md, "Scaling").
constexpr double kAutoDenseMaxMb = 128.0;
pm::field::FieldLayout layoutFor(std::size_t cells, const BuildParams& params);
// Throws MemoryLimitError when estimatedBuildBytes exceeds params.max_memory_mb.
void checkMemory(const pm::field::GridGeometry2D& g, const BuildParams& params,
                 const std::string& source, double extra_bytes_per_cell = 0.0);

struct SourceGrid {
  pm::field::OccupancyGrid2D occupancy;
  std::string description;
  std::vector<std::pair<std::string, std::string>> parameters;
};

using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// Reads the source into an occupancy grid. Bad input throws pm::io::InputError (or
// ConfigError); too big throws MemoryLimitError; bad params std::invalid_argument.
SourceGrid loadSourceGrid(const std::string& path, const BuildParams& params,
                          const ProgressFn& progress = {});

// loadSourceGrid, then checks (no occupied cell = InputError), then the field; an
// OctoMap goes to buildOctoMap.
pm::mapfile::MapData buildMap(const std::string& path, const BuildParams& params,
                              const ProgressFn& progress = {});

// The field and metadata for an occupancy grid already in memory.
pm::mapfile::MapData buildMapFromGrid(SourceGrid grid, const BuildParams& params,
                                      const std::string& path_for_errors);

}  // namespace pm::mapbuild
