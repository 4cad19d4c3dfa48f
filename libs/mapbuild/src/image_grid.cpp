#include "pm/mapbuild/image_grid.hpp"

#include <algorithm>
#include <any>
#include <cmath>
#include <filesystem>
#include <map>
#include <mrpt/containers/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <variant>

#include "pm/common/numeric.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/mrpt_io/mrpt_error.hpp"

namespace pm::mapbuild {
namespace {

using pm::io::InputError;

using mrpt::containers::yaml;

// A scalar node's text ("" for a sequence or a map).
std::string scalarText(const yaml::node_t& n) {
  if (!n.isScalar()) return "";
  const yaml::scalar_t& v = std::get<yaml::scalar_t>(n.d);
  if (v.type() == typeid(std::string)) return std::any_cast<std::string>(v);
  return yaml(n).as<std::string>();
}

struct YamlValue {
  const yaml::node_t* node;
  std::size_t line;  // 1-based, of the value
  std::string text;  // a scalar's text, "[a, b, ...]" for a sequence
};

// The yaml's top-level keys, each with its line and text. MRPT's yaml parses; a
// duplicate key, which it would take silently, is an error here.
class YamlKeys {
 public:
  YamlKeys(const std::string& text, const std::string& name) : name_(name) {
    try {
      doc_ = yaml::FromText(text);
    } catch (const std::exception& e) {
      throw InputError(name, "", "not valid YAML: " + pm::mrpt_io::describeMrptError(e.what()));
    }
    if (!doc_.isMap()) {
      throw InputError(name, "", "expected \"key: value\" lines (a map_server yaml)");
    }
    for (const auto& [k, v] : doc_.asMap()) add(k, v);
  }
  YamlKeys(const YamlKeys&) = delete;  // the values point into doc_
  YamlKeys& operator=(const YamlKeys&) = delete;

  bool has(const std::string& key) const { return kv_.count(key) > 0; }
  const YamlValue& need(const std::string& key) const {
    const auto it = kv_.find(key);
    if (it == kv_.end()) {
      throw InputError(name_, "",
                       "missing key '" + key +
                           "' (a map_server yaml needs image, resolution, origin, negate, "
                           "occupied_thresh and free_thresh)");
    }
    return it->second;
  }
  InputError fail(const std::string& key, const std::string& expected) const {
    const YamlValue& v = kv_.at(key);
    return InputError(name_, "line " + std::to_string(v.line),
                      key + ": expected " + expected + ", got \"" + v.text + "\"");
  }
  double number(const std::string& key) const {
    double v = 0;
    if (!pm::io::parseFinite(need(key).text, v)) throw fail(key, "a number");
    return v;
  }

 private:
  void add(const yaml::node_t& k, const yaml::node_t& v) {
    YamlValue y{&v, static_cast<std::size_t>(v.marks.line) + 1, scalarText(v)};
    // MRPT's parser keeps the last of two equal keys: the key then still marks the line
    // of the first, the value that of the second.
    if (v.isScalar() && k.marks.line != v.marks.line) {
      throw InputError(name_, "line " + std::to_string(y.line),
                       "duplicate key '" + scalarText(k) + "' (first on line " +
                           std::to_string(k.marks.line + 1) + ")");
    }
    if (v.isSequence()) {
      y.text = "[";
      for (const yaml::node_t& item : std::get<yaml::sequence_t>(v.d)) {
        y.text += (y.text.size() > 1 ? ", " : "") + scalarText(item);
      }
      y.text += "]";
    }
    kv_[scalarText(k)] = y;
  }

  std::string name_;
  yaml doc_;
  std::map<std::string, YamlValue> kv_;
};

pm::Pose2D origin(const YamlKeys& keys) {
  const YamlValue& origin = keys.need("origin");
  std::vector<double> o;
  if (origin.node->isSequence()) {
    for (const yaml::node_t& item : std::get<yaml::sequence_t>(origin.node->d)) {
      double v = 0;
      if (!pm::io::parseFinite(scalarText(item), v))
        throw keys.fail("origin", "[x, y, yaw] with three numbers");
      o.push_back(v);
    }
  }
  if (o.size() != 3) throw keys.fail("origin", "[x, y, yaw] with three numbers");
  return {o[0], o[1], o[2]};
}

bool negate(const YamlKeys& keys) {
  const std::string negate = keys.need("negate").text;
  if (negate == "0" || negate == "false") return false;
  if (negate == "1" || negate == "true") return true;
  throw keys.fail("negate", "0 or 1");
}

void thresholds(const YamlKeys& keys, RosMapYaml& y) {
  y.occupied_thresh = keys.number("occupied_thresh");
  y.free_thresh = keys.number("free_thresh");
  if (!(y.occupied_thresh > 0 && y.occupied_thresh <= 1)) {
    throw keys.fail("occupied_thresh", "a probability in (0, 1]");
  }
  if (!(y.free_thresh >= 0 && y.free_thresh < y.occupied_thresh)) {
    throw keys.fail("free_thresh", "a probability in [0, occupied_thresh)");
  }
}

RosMapYaml::Mode mode(const YamlKeys& keys) {
  if (!keys.has("mode")) return RosMapYaml::Mode::kTrinary;
  const std::string mode = keys.need("mode").text;
  if (mode == "trinary") return RosMapYaml::Mode::kTrinary;
  if (mode == "scale") return RosMapYaml::Mode::kScale;
  throw keys.fail("mode", "trinary or scale (raw is not supported: it has no thresholds)");
}

}  // namespace

// mrpt::containers::yaml parses; the map_server semantics are checked here.
RosMapYaml parseRosMapYaml(const std::string& text, const std::string& name) {
  const YamlKeys keys(text, name);
  RosMapYaml y;
  y.image = keys.need("image").text;
  if (y.image.empty()) throw keys.fail("image", "an image file name");
  y.resolution = keys.number("resolution");
  if (!(y.resolution > 0)) throw keys.fail("resolution", "a resolution > 0 (metres per pixel)");
  y.origin = origin(keys);
  y.negate = negate(keys);
  thresholds(keys, y);
  y.mode = mode(keys);
  namespace fs = std::filesystem;
  const fs::path image(y.image);
  y.image_path =
      image.is_absolute() ? image.string() : (fs::path(name).parent_path() / image).string();
  return y;
}

std::vector<std::uint8_t> classifyPixels(const GreyImage& im, const RosMapYaml& rules) {
  std::vector<std::uint8_t> local(std::size_t(im.width) * im.height, pm::field::kUnknown);
  for (int row = 0; row < im.height; ++row) {
    const int j = im.height - 1 - row;
    for (int i = 0; i < im.width; ++i) {
      const std::size_t p = std::size_t(row) * im.width + i;
      double v = im.grey[p];
      if (rules.negate) v = 255.0 - v;
      const double occ = (255.0 - v) / 255.0;
      std::uint8_t s = pm::field::kUnknown;
      if (occ > rules.occupied_thresh) {
        s = pm::field::kOccupied;
      } else if (occ < rules.free_thresh) {
        s = pm::field::kFree;
      }
      if (rules.mode == RosMapYaml::Mode::kScale && !im.alpha.empty() && im.alpha[p] == 0) {
        s = pm::field::kUnknown;
      }
      local[std::size_t(j) * im.width + i] = s;
    }
  }
  return local;
}

pm::field::GridGeometry2D placedGeometry(int width, int height, double res,
                                         const pm::Pose2D& o, double target_res) {
  pm::field::GridGeometry2D g;
  g.resolution = target_res;
  if (o.theta == 0.0) {
    g.origin_x = o.x;
    g.origin_y = o.y;
    g.width = pm::saturatingCeil<int>(width * res / target_res - 1e-9);
    g.height = pm::saturatingCeil<int>(height * res / target_res - 1e-9);
    return g;
  }
  const double c = std::cos(o.theta), s = std::sin(o.theta);
  double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
  for (const double lx : {0.0, width * res}) {
    for (const double ly : {0.0, height * res}) {
      const double x = o.x + c * lx - s * ly, y = o.y + s * lx + c * ly;
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
      y_min = std::min(y_min, y);
      y_max = std::max(y_max, y);
    }
  }
  g.origin_x = x_min;
  g.origin_y = y_min;
  g.width = pm::saturatingCeil<int>((x_max - x_min) / target_res - 1e-9);
  g.height = pm::saturatingCeil<int>((y_max - y_min) / target_res - 1e-9);
  return g;
}

pm::field::OccupancyGrid2D placeLocalGrid(const pm::field::CellStates& local, int width,
                                          int height, double res, const pm::Pose2D& o,
                                          double target_res) {
  const pm::field::GridGeometry2D g = placedGeometry(width, height, res, o, target_res);
  pm::field::OccupancyGrid2D out(g, pm::field::kUnknown);
  if (o.theta == 0.0 && target_res == res) {
    out.state = local;
    return out;
  }
  const double c = std::cos(o.theta), s = std::sin(o.theta);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const double dx = g.cellCenterX(ix) - o.x, dy = g.cellCenterY(iy) - o.y;
      const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
      const long i = pm::saturatingFloor<long>(lx / res);
      const long j = pm::saturatingFloor<long>(ly / res);
      if (i < 0 || j < 0 || i >= width || j >= height) continue;
      out.state[g.index(ix, iy)] = local[std::size_t(j) * width + i];
    }
  }
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      if (local[std::size_t(j) * width + i] != pm::field::kOccupied) continue;
      const double lx = (i + 0.5) * res, ly = (j + 0.5) * res;
      const double wx = o.x + c * lx - s * ly, wy = o.y + s * lx + c * ly;
      const long ix = pm::saturatingFloor<long>((wx - g.origin_x) / target_res);
      const long iy = pm::saturatingFloor<long>((wy - g.origin_y) / target_res);
      if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) continue;
      out.state[g.index(int(ix), int(iy))] = pm::field::kOccupied;
    }
  }
  return out;
}

GreyImage loadGreyImage(const std::string& path) {
  pm::io::requireFile(path);
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("cannot decode the image: ") + e.what());
  }
  if (m.empty()) {
    throw InputError(path, "", "cannot decode the image (corrupt, truncated or not a PNG/PGM)");
  }
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 257.0);
  } else if (m.depth() != CV_8U) {
    throw InputError(path, "", "unsupported pixel depth (expected 8 or 16 bit)");
  }
  const int ch = m.channels();
  if (ch != 1 && ch != 2 && ch != 3 && ch != 4) {
    throw InputError(path, "", "unsupported channel count " + std::to_string(ch));
  }
  GreyImage im;
  im.width = m.cols;
  im.height = m.rows;
  im.grey.resize(std::size_t(im.width) * im.height);
  const bool has_alpha = ch == 2 || ch == 4;
  if (has_alpha) im.alpha.resize(im.grey.size());
  const int colour = has_alpha ? ch - 1 : ch;
  for (int r = 0; r < m.rows; ++r) {
    const std::uint8_t* px = m.ptr<std::uint8_t>(r);
    for (int c = 0; c < m.cols; ++c, px += ch) {
      int sum = 0;
      for (int k = 0; k < colour; ++k) sum += px[k];
      const std::size_t p = std::size_t(r) * im.width + c;
      im.grey[p] = static_cast<std::uint8_t>((sum + colour / 2) / colour);
      if (has_alpha) im.alpha[p] = px[ch - 1];
    }
  }
  return im;
}

}  // namespace pm::mapbuild
