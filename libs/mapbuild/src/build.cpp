#include "pm/mapbuild/build.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "mrpt_source.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/io/path.hpp"
#include "pm/mapbuild/image_grid.hpp"
#include "pm/mapbuild/msl_field.hpp"

namespace pm::mapbuild {
namespace {


using pm::io::InputError;

constexpr double kDefaultResolution = 0.05;

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void requireNoOrigin(const BuildParams& p, SourceKind kind) {
  if (p.origin_given) {
    throw std::invalid_argument(std::string("--origin applies to plain images only; a ") +
                                sourceKindName(kind) + " carries its own georeferencing");
  }
}

ProbabilityThresholds thresholds(const BuildParams& p) {
  return {p.occupied_thresh, p.free_thresh};
}

std::vector<std::pair<std::string, std::string>> thresholdParams(const BuildParams& p) {
  return {{"occupied_thresh", num(p.occupied_thresh)}, {"free_thresh", num(p.free_thresh)}};
}

// A grid source asked for another resolution is resampled (image_grid.hpp's rule).
pm::field::OccupancyGrid2D maybeResample(pm::field::OccupancyGrid2D grid, const BuildParams& p,
                                         const std::string& path) {
  const pm::field::GridGeometry2D& g = grid.geometry;
  if (p.resolution_m <= 0 || p.resolution_m == g.resolution) return grid;
  const pm::Pose2D origin{g.origin_x, g.origin_y, 0.0};
  checkMemory(placedGeometry(g.width, g.height, g.resolution, origin, p.resolution_m), p, path);
  return placeLocalGrid(grid.state, g.width, g.height, g.resolution, origin, p.resolution_m);
}

// The one occupancy rule for range scans at known poses (CARMEN logs, simplemaps): each
// beam ray-cast through the grid, hits against misses (scan_grid.hpp).
SourceGrid gridFromScans(const std::vector<RangeScan>& scans, const BuildParams& p,
                         const std::string& path, const ProgressFn& progress) {
  const double res = p.resolution_m > 0 ? p.resolution_m : kDefaultResolution;
  const pm::field::GridGeometry2D g = scanGridGeometry(scans, res, p.scans);
  checkMemory(g, p, path, 8.0);  // hit and miss counters
  SourceGrid out;
  out.occupancy = occupancyFromScans(scans, g, p.scans, progress);
  out.parameters = {{"scan_max_range_m", num(p.scans.max_range_m)},
                    {"scan_free_range_m", num(p.scans.free_range_m)},
                    {"scan_occupied_ratio", num(p.scans.occupied_ratio)},
                    {"scan_min_hits", std::to_string(p.scans.min_hits)}};
  return out;
}

SourceGrid loadCarmen(const std::string& path, const BuildParams& p, const ProgressFn& progress) {
  io::requireFile(path);
  const pm::carmen::CarmenLog log = pm::carmen::readCarmenLog(path);
  if (!log.error.empty()) {
    // A map from half a log is a wrong map; refuse rather than build it.
    throw InputError(path, "", "bad CARMEN log: " + log.error);
  }
  std::vector<RangeScan> scans;
  for (const pm::carmen::CarmenLaser& l : log.lasers) {
    if (l.kind != pm::carmen::CarmenLaser::Kind::kFront &&
        l.kind != pm::carmen::CarmenLaser::Kind::kRobotLaser) {
      continue;
    }
    scans.push_back({l.laser_pose, l.angle_start_rad, l.angle_step_rad, l.range_max_m, l.ranges});
  }
  if (scans.empty()) {
    throw InputError(path, "", "no FLASER (or ROBOTLASER1) line with a pose: nothing to map");
  }
  SourceGrid out = gridFromScans(scans, p, path, progress);
  out.description = "CARMEN log " + fileName(path) + ": " + std::to_string(scans.size()) +
                    " laser keyframes at their logged (SLAM-corrected) poses, " +
                    std::to_string(scans.front().ranges.size()) + " beams in the first";
  return out;
}

SourceGrid loadRosYaml(const std::string& path, const BuildParams& p) {
  io::requireFile(path);
  const RosMapYaml y = parseRosMapYaml(pm::io::readWholeFile(path), path);
  const GreyImage im = loadGreyImage(y.image_path);
  const double res = p.resolution_m > 0 ? p.resolution_m : y.resolution;
  checkMemory(placedGeometry(im.width, im.height, y.resolution, y.origin, res), p, path);
  SourceGrid out;
  out.occupancy = placeLocalGrid(classifyPixels(im, y), im.width, im.height, y.resolution,
                                 y.origin, res);
  out.description = "ROS map_server map " + fileName(path) + " (image " + y.image + ", " +
                    std::to_string(im.width) + " x " + std::to_string(im.height) + " px at " +
                    num(y.resolution) + " m)";
  out.parameters = {{"ros_origin",
                     num(y.origin.x) + "," + num(y.origin.y) + "," + num(y.origin.theta)},
                    {"ros_negate", y.negate ? "1" : "0"},
                    {"ros_occupied_thresh", num(y.occupied_thresh)},
                    {"ros_free_thresh", num(y.free_thresh)},
                    {"ros_mode", y.mode == RosMapYaml::Mode::kScale ? "scale" : "trinary"}};
  return out;
}

SourceGrid loadPlainImage(const std::string& path, const BuildParams& p) {
  if (!(p.resolution_m > 0)) {
    throw std::invalid_argument("a plain image needs --resolution (metres per pixel)");
  }
  const GreyImage im = loadGreyImage(path);
  RosMapYaml rules;  // map_server's default thresholds, dark = occupied
  const pm::Pose2D origin{p.origin_x_m, p.origin_y_m, 0.0};
  checkMemory(placedGeometry(im.width, im.height, p.resolution_m, origin, p.resolution_m), p, path);
  SourceGrid out;
  out.occupancy = placeLocalGrid(classifyPixels(im, rules), im.width, im.height, p.resolution_m,
                                 origin, p.resolution_m);
  out.description = "image " + fileName(path) + " (" + std::to_string(im.width) + " x " +
                    std::to_string(im.height) + " px), dark = occupied";
  out.parameters = {{"image_occupied_thresh", num(rules.occupied_thresh)},
                    {"image_free_thresh", num(rules.free_thresh)}};
  return out;
}

SourceGrid loadMsl(const std::string& path, const BuildParams& p) {
  io::requireFile(path);
  const MslMapSpec spec = loadMslFieldIni(path);
  const double res = p.resolution_m > 0 ? p.resolution_m : spec.resolution_m;
  checkMemory(mslFieldGeometry(spec.field, res), p, path);
  SourceGrid out;
  out.occupancy = rasteriseMslField(spec.field, res);
  const MslFieldSpec& f = spec.field;
  out.description = "RoboCup MSL field " + fileName(path) + " (" + num(f.length_m) + " x " +
                    num(f.width_m) + " m, lines " + num(f.line_width_m) + " m)";
  out.parameters = {{"msl_length_m", num(f.length_m)},
                    {"msl_width_m", num(f.width_m)},
                    {"msl_penalty_area_width_m", num(f.penalty_area_width_m)},
                    {"msl_goal_area_width_m", num(f.goal_area_width_m)},
                    {"msl_penalty_area_length_m", num(f.penalty_area_length_m)},
                    {"msl_goal_area_length_m", num(f.goal_area_length_m)},
                    {"msl_corner_arc_radius_m", num(f.corner_arc_radius_m)},
                    {"msl_centre_circle_diameter_m", num(f.centre_circle_diameter_m)},
                    {"msl_penalty_mark_distance_m", num(f.penalty_mark_distance_m)},
                    {"msl_mark_diameter_m", num(f.mark_diameter_m)},
                    {"msl_line_width_m", num(f.line_width_m)},
                    {"msl_border_m", num(f.border_m)}};
  return out;
}

}  // namespace

SourceKind sourceKindOf(const std::string& path) {
  switch (io::fileKind(path)) {
    case io::FileKind::kMrptSimpleMap: return SourceKind::kMrptSimpleMap;
    case io::FileKind::kMrptGridMap: return SourceKind::kMrptGridMap;
    case io::FileKind::kRosYaml: return SourceKind::kRosYaml;
    case io::FileKind::kImage: return SourceKind::kImage;
    case io::FileKind::kIni: return SourceKind::kMslField;
    case io::FileKind::kOctoMap: return SourceKind::kOctoMap;
    case io::FileKind::kCarmenLog: return SourceKind::kCarmenLog;
    default: break;
  }
  throw InputError(path, "",
                   "unknown input type (by extension); pm-map-build --help lists the types");
}

const char* sourceKindName(SourceKind kind) {
  switch (kind) {
    case SourceKind::kMrptSimpleMap: return "MRPT simplemap";
    case SourceKind::kMrptGridMap: return "MRPT gridmap";
    case SourceKind::kRosYaml: return "ROS map_server yaml";
    case SourceKind::kImage: return "plain image";
    case SourceKind::kCarmenLog: return "CARMEN log";
    case SourceKind::kMslField: return "MSL field INI";
    case SourceKind::kOctoMap: return "OctoMap 3D map";
  }
  return "?";
}

std::string inputTypesHelp() {
  return "  .simplemap .simplemap.gz   MRPT keyframes (poses + scans), gridded at --resolution "
         "(default 0.05)\n"
         "  .gridmap .gridmap.gz       MRPT COccupancyGridMap2D\n"
         "  .yaml .yml                 ROS map_server map (+ its .pgm/.png): resolution, "
         "origin x y yaw,\n"
         "                             negate, occupied_thresh, free_thresh, mode "
         "trinary|scale\n"
         "  .png .pgm                  plain image, dark = occupied; needs --resolution, "
         "optional --origin x,y\n"
         "  .log .clf (.gz .bz2)       CARMEN log with SLAM-corrected poses: FLASER keyframes "
         "ray-cast\n"
         "                             at --resolution (default 0.05)\n"
         "  .ini                       RoboCup MSL field (configs/msl-field-*.ini)\n"
         "  .bt .ot                    OctoMap (3D): the band z >= --z-min as a 3D field plus\n"
         "                             the free space at the robot's height\n";
}

double estimatedBuildBytes(std::size_t cells, double extra_bytes_per_cell,
                           pm::field::FieldLayout layout) {
  if (layout == pm::field::FieldLayout::kBlocks4) {
    // occupancy 1 + capped squared distances in float 4 + blocks at most 4 x (32/31)^2 +
    // the cells of a row of blocks; the file is streamed (measured: 7.3 bytes a cell on
    // the 1 km² campus, docs/performance.md).
    return double(cells) * (10.0 + extra_bytes_per_cell);
  }
  // occupancy 1 + field 16 + EDT sites 1 + squared distances 8 + encoded file 17.
  return double(cells) * (43.0 + extra_bytes_per_cell);
}

pm::field::FieldLayout layoutFor(std::size_t cells, const BuildParams& p) {
  if (p.field_layout) return *p.field_layout;
  const double dense_mb = double(cells) * sizeof(pm::field::FieldCell) / (1024.0 * 1024.0);
  return dense_mb <= kAutoDenseMaxMb ? pm::field::FieldLayout::kDense16
                                     : pm::field::FieldLayout::kBlocks4;
}

void checkMemory(const pm::field::GridGeometry2D& g, const BuildParams& p,
                 const std::string& source, double extra_bytes_per_cell) {
  const double need_mb =
      estimatedBuildBytes(g.cells(), extra_bytes_per_cell, layoutFor(g.cells(), p)) /
      (1024.0 * 1024.0);
  if (g.width > 0 && g.height > 0 && need_mb <= p.max_memory_mb) return;
  std::ostringstream msg;
  msg << source << ": the map would be " << g.width << " x " << g.height << " cells at "
      << g.resolution << " m and need about " << std::fixed << std::setprecision(1) << need_mb
      << " MB to build, more than --max-memory-mb " << std::defaultfloat << std::setprecision(6) << p.max_memory_mb
      << " (use a coarser --resolution or raise the limit)";
  if (g.width <= 0 || g.height <= 0) {
    throw InputError(source, "", "the map has no cells");
  }
  throw MemoryLimitError(msg.str());
}

SourceGrid loadSourceGrid(const std::string& path, const BuildParams& p,
                          const ProgressFn& progress) {
  if (!(p.resolution_m >= 0) || !std::isfinite(p.resolution_m)) {
    throw std::invalid_argument("resolution must be > 0, got " + num(p.resolution_m));
  }
  const SourceKind kind = sourceKindOf(path);
  if (kind != SourceKind::kImage) requireNoOrigin(p, kind);
  SourceGrid out;
  switch (kind) {
    case SourceKind::kCarmenLog:
      out = loadCarmen(path, p, progress);
      break;
    case SourceKind::kRosYaml:
      out = loadRosYaml(path, p);
      break;
    case SourceKind::kImage:
      out = loadPlainImage(path, p);
      break;
    case SourceKind::kMslField:
      out = loadMsl(path, p);
      break;
    case SourceKind::kMrptGridMap: {
      auto grid = loadMrptGridMap(path, thresholds(p),
                                  [&](const pm::field::GridGeometry2D& g, double mrpt_bytes) {
                                    checkMemory(g, p, path, mrpt_bytes);
                                  });
      checkMemory(grid.geometry, p, path);
      const double native = grid.geometry.resolution;
      out.occupancy = maybeResample(std::move(grid), p, path);
      out.description =
          "MRPT gridmap " + fileName(path) + " (native resolution " + num(native) + " m)";
      out.parameters = thresholdParams(p);
      break;
    }
    case SourceKind::kMrptSimpleMap: {
      std::size_t keyframes = 0;
      const std::vector<RangeScan> scans = loadMrptSimpleMapScans(path, &keyframes);
      out = gridFromScans(scans, p, path, progress);
      out.description = "MRPT simplemap " + fileName(path) + ": " + std::to_string(keyframes) +
                        " keyframes, " + std::to_string(scans.size()) +
                        " laser scans ray-cast like a CARMEN log's";
      break;
    }
    case SourceKind::kOctoMap:
      io::requireFile(path);
      throw std::invalid_argument("an OctoMap makes a 3D field, not a planar grid: use buildMap");
  }
  return out;
}

pm::mapfile::MapData buildMapFromGrid(SourceGrid grid, const BuildParams& p,
                                      const std::string& path) {
  if (!(p.d_max_m > 0) || !std::isfinite(p.d_max_m)) {
    throw std::invalid_argument("d_max must be > 0, got " + num(p.d_max_m));
  }
  checkMemory(grid.occupancy.geometry, p, path);
  if (grid.occupancy.count(pm::field::kOccupied) == 0) {
    throw InputError(path, "",
                     "the map has no occupied cell, so there is nothing to match against "
                     "(wrong thresholds, negate, or an empty log?)");
  }
  pm::mapfile::MapData map;
  const pm::field::FieldLayout layout = layoutFor(grid.occupancy.geometry.cells(), p);
  map.field = pm::field::GridField2D::build(grid.occupancy,
                                            pm::field::FieldParams{p.d_max_m, layout});
  map.occupancy = std::move(grid.occupancy);
  map.meta.source = std::move(grid.description);
  map.meta.parameters = {{"input", fileName(path)},
                         {"resolution_m", num(map.occupancy.geometry.resolution)},
                         {"d_max_m", num(p.d_max_m)},
                         {"field_layout", pm::field::toString(layout)},
                         {"builder", "pm-map-build"}};
  for (auto& kv : grid.parameters) map.meta.parameters.push_back(std::move(kv));
  return map;
}

pm::mapfile::MapData buildMap(const std::string& path, const BuildParams& p,
                              const ProgressFn& progress) {
  if (sourceKindOf(path) == SourceKind::kOctoMap) {
    requireNoOrigin(p, SourceKind::kOctoMap);
    return buildOctoMap(path, p);
  }
  return buildMapFromGrid(loadSourceGrid(path, p, progress), p, path);
}

}  // namespace pm::mapbuild
