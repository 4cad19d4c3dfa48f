#include "pm/mapbuild/ros_export.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <sstream>
#include <string>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/io/number.hpp"

namespace pm::mapbuild {
namespace {

// map_saver's values: with occupied_thresh 0.65 and free_thresh 0.196, occ = (255 - v) / 255
// gives 1.0 (occupied), 0.0039 (free) and 0.1961 (between the two: unknown).
constexpr std::uint8_t kOccupiedGrey = 0, kFreeGrey = 254, kUnknownGrey = 205;

// The shortest decimal that reads back as v (0.05, not 0.050000000000000003).
std::string num(double v) {
  for (int digits = 6;; ++digits) {
    std::ostringstream o;
    o.precision(digits);
    o << v;
    double back = 0.0;
    if (digits >= 17 || (pm::io::parseFinite(o.str(), back) && back == v)) return o.str();
  }
}

}  // namespace

std::string rosMapYaml(const pm::field::OccupancyGrid2D& grid, const std::string& image) {
  const pm::field::GridGeometry2D& g = grid.geometry;
  return "image: " + image + "\nmode: trinary\nresolution: " + num(g.resolution) + "\norigin: [" +
         num(g.origin_x) + ", " + num(g.origin_y) +
         ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

std::string rosMapPgm(const pm::field::OccupancyGrid2D& grid) {
  const pm::field::GridGeometry2D& g = grid.geometry;
  cv::Mat img(g.height, g.width, CV_8UC1);
  for (int iy = 0; iy < g.height; ++iy) {
    auto* row = img.ptr<std::uint8_t>(g.height - 1 - iy);  // the image's top row is the largest y
    for (int ix = 0; ix < g.width; ++ix) {
      const std::uint8_t s = grid.state[g.index(ix, iy)];
      row[ix] = s == pm::field::kOccupied ? kOccupiedGrey
                : s == pm::field::kFree   ? kFreeGrey
                                          : kUnknownGrey;
    }
  }
  std::vector<std::uint8_t> bytes;
  cv::imencode(".pgm", img, bytes, {cv::IMWRITE_PXM_BINARY, 1});
  return std::string(bytes.begin(), bytes.end());
}

std::string writeRosMap(const std::string& yaml_path, const pm::field::OccupancyGrid2D& grid) {
  if (pm::io::fileKind(yaml_path) != pm::io::FileKind::kRosYaml) {
    throw pm::io::InputError(yaml_path, "",
                             "a map_server map is a .yaml file (with its .pgm beside it)");
  }
  namespace fs = std::filesystem;
  const fs::path pgm = fs::path(yaml_path).replace_extension(".pgm");
  // Both are written before either is committed, so a failure leaves neither behind.
  pm::io::AtomicFile image(pgm.string());
  image.stream() << rosMapPgm(grid);
  pm::io::AtomicFile yaml(yaml_path);
  yaml.stream() << rosMapYaml(grid, pgm.filename().string());
  image.commit();
  yaml.commit();
  return pgm.string();
}

}  // namespace pm::mapbuild
