#include "pm/mapbuild/image_grid.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "pm/common/numeric.hpp"
#include "pm/io/error.hpp"

namespace pm::mapbuild {
namespace {

using pm::io::InputError;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

// A '#' starts a comment unless it is inside quotes.
std::string stripComment(const std::string& line) {
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

bool parseDouble(const std::string& s, double* v) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(t.c_str(), &end);
  return errno == 0 && end == t.c_str() + t.size() && std::isfinite(*v);
}

struct YamlValue {
  std::string text;
  std::size_t line;
};

}  // namespace

RosMapYaml parseRosMapYaml(const std::string& text, const std::string& name) {
  std::map<std::string, YamlValue> kv;
  std::istringstream in(text);
  std::string raw;
  std::size_t line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(stripComment(raw));
    if (line.empty() || line == "---") continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      throw InputError(name, "line " + std::to_string(line_no),
                       R"(expected "key: value", got ")" + line + "\"");
    }
    const std::string key = trim(line.substr(0, colon));
    if (kv.count(key)) {
      throw InputError(name, "line " + std::to_string(line_no),
                       "duplicate key '" + key + "' (first on line " +
                           std::to_string(kv[key].line) + ")");
    }
    kv[key] = {trim(line.substr(colon + 1)), line_no};
  }

  auto need = [&](const std::string& key) -> const YamlValue& {
    const auto it = kv.find(key);
    if (it == kv.end()) {
      throw InputError(name, "",
                       "missing key '" + key +
                           "' (a map_server yaml needs image, resolution, origin, negate, "
                           "occupied_thresh and free_thresh)");
    }
    return it->second;
  };
  auto fail = [&](const std::string& key, const std::string& expected) {
    const YamlValue& v = kv.at(key);
    return InputError(name, "line " + std::to_string(v.line),
                      key + ": expected " + expected + ", got \"" + v.text + "\"");
  };
  auto number = [&](const std::string& key) {
    double v = 0;
    if (!parseDouble(unquote(need(key).text), &v)) throw fail(key, "a number");
    return v;
  };

  RosMapYaml y;
  y.image = unquote(need("image").text);
  if (y.image.empty()) throw fail("image", "an image file name");
  y.resolution = number("resolution");
  if (!(y.resolution > 0)) throw fail("resolution", "a resolution > 0 (metres per pixel)");

  const std::string origin = need("origin").text;
  std::vector<double> o;
  if (origin.size() >= 2 && origin.front() == '[' && origin.back() == ']') {
    std::stringstream items(origin.substr(1, origin.size() - 2));
    std::string item;
    while (std::getline(items, item, ',')) {
      double v = 0;
      if (!parseDouble(item, &v)) throw fail("origin", "[x, y, yaw] with three numbers");
      o.push_back(v);
    }
  }
  if (o.size() != 3) throw fail("origin", "[x, y, yaw] with three numbers");
  y.origin = {o[0], o[1], o[2]};

  const std::string negate = unquote(need("negate").text);
  if (negate == "0" || negate == "false") {
    y.negate = false;
  } else if (negate == "1" || negate == "true") {
    y.negate = true;
  } else {
    throw fail("negate", "0 or 1");
  }
  y.occupied_thresh = number("occupied_thresh");
  y.free_thresh = number("free_thresh");
  if (!(y.occupied_thresh > 0 && y.occupied_thresh <= 1)) {
    throw fail("occupied_thresh", "a probability in (0, 1]");
  }
  if (!(y.free_thresh >= 0 && y.free_thresh < y.occupied_thresh)) {
    throw fail("free_thresh", "a probability in [0, occupied_thresh)");
  }
  if (kv.count("mode")) {
    const std::string mode = unquote(kv["mode"].text);
    if (mode == "trinary") {
      y.mode = RosMapYaml::Mode::kTrinary;
    } else if (mode == "scale") {
      y.mode = RosMapYaml::Mode::kScale;
    } else {
      throw fail("mode", "trinary or scale (raw is not supported: it has no thresholds)");
    }
  }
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

pm::field::OccupancyGrid2D placeLocalGrid(const std::vector<std::uint8_t>& local, int width,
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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "", "no such image file");
  }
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
