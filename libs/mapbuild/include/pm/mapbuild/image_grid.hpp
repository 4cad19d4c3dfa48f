#pragma once
// Occupancy grids from map images: ROS map_server (yaml + pgm/png) and plain images.
// Pixel decoding and placement are in memory; only the load* functions touch files.

#include <cstdint>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/field/grid2d.hpp"

namespace pm::mapbuild {

// 8-bit image, row 0 at the top (image convention). alpha is empty when opaque.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> grey;   // channel average, as map_server computes it
  std::vector<std::uint8_t> alpha;  // empty, or one value per pixel
};

// The fields of a map_server yaml (ROS wiki map_server, "YAML format").
struct RosMapYaml {
  std::string image;  // as written in the yaml
  std::string image_path;  // resolved against the yaml's folder
  double resolution = 0.0;
  pm::Pose2D origin;  // pose of the lower-left pixel's corner; yaw rotates the image
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  enum class Mode { kTrinary, kScale } mode = Mode::kTrinary;
};

// Parses the map_server keys (image, resolution, origin, negate, occupied_thresh,
// free_thresh required; mode optional). `name` is used in errors, which are
// InputError with the line number and what was expected.
RosMapYaml parseRosMapYaml(const std::string& text, const std::string& name);

// Pixel -> CellState by map_server's rule: occ = (255 - v) / 255 (v inverted when
// negate), occupied above occupied_thresh, free below free_thresh, else unknown; in
// scale mode a fully transparent pixel is unknown. Cells are in image-local layout:
// local cell (i, j) is pixel column i, row height-1-j.
std::vector<std::uint8_t> classifyPixels(const GreyImage& image, const RosMapYaml& rules);

// Puts local cells (width x height at `resolution`, lower-left corner at `origin`
// rotated by origin.theta) into an axis-aligned world grid at target_resolution.
// Without rotation and at the same resolution the cells are copied; otherwise every
// target cell takes its nearest source cell, and every occupied source cell also marks
// the target cell under its centre, so a thin wall survives downsampling.
pm::field::OccupancyGrid2D placeLocalGrid(const pm::field::CellStates& local, int width,
                                          int height, double resolution,
                                          const pm::Pose2D& origin, double target_resolution);

// The axis-aligned world geometry placeLocalGrid would produce (for memory checks).
pm::field::GridGeometry2D placedGeometry(int width, int height, double resolution,
                                         const pm::Pose2D& origin, double target_resolution);

// Reads a .png/.pgm (8 or 16 bit, grey/RGB/RGBA) through OpenCV; InputError when the
// file is missing or cannot be decoded.
GreyImage loadGreyImage(const std::string& path);

}  // namespace pm::mapbuild
