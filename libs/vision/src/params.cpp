#include "pm/vision/params.hpp"

#include <cmath>
#include <sstream>

#include "pm/io/error.hpp"

namespace pm::vision {
namespace {

using pm::io::ConfigError;
using pm::io::ConfigReader;

std::string placeOf(const ConfigReader& r, const std::string& section, const std::string& key) {
  const auto* e = r.document().find(section, key);
  return e ? "line " + std::to_string(e->line) : "[" + section + "]";
}

[[noreturn]] void fail(const ConfigReader& r, const std::string& section, const std::string& key,
                       const std::string& msg) {
  throw ConfigError(r.document().name(), placeOf(r, section, key),
                    "[" + section + "] " + key + " " + msg);
}

template <typename T>
void range(ConfigReader& r, const std::string& section, const std::string& key, T& v, T lo, T hi,
           bool open_lo = false) {
  r.get(section, key, v);
  const bool ok = std::isfinite(double(v)) && (open_lo ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    std::ostringstream s;
    s << "= " << v << " is out of range, allowed " << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
    fail(r, section, key, s.str());
  }
}

// Numbers separated by commas and/or spaces.
std::vector<double> numbers(ConfigReader& r, const std::string& section, const std::string& key,
                            const std::string& text) {
  std::string t = text;
  for (char& c : t) {
    if (c == ',' || c == ':') c = ' ';
  }
  std::istringstream in(t);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(v)) {
      fail(r, section, key, "expects numbers separated by commas, got '" + tok + "'");
    }
    out.push_back(v);
  }
  return out;
}

std::string joined(const std::vector<double>& v) {
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  return s.str();
}

void readList(ConfigReader& r, const std::string& section, const std::string& key,
              std::vector<double>& v) {
  std::string text = joined(v);
  r.get(section, key, text);
  v = numbers(r, section, key, text);
}

void readBox(ConfigReader& r, const std::string& key, HsvBox& b) {
  std::ostringstream s;
  s << b.h_min << ' ' << b.h_max << ' ' << b.s_min << ' ' << b.s_max << ' ' << b.v_min << ' ' << b.v_max;
  std::string text = s.str();
  r.get("lut", key, text);
  const std::vector<double> v = numbers(r, "lut", key, text);
  if (v.size() != 6) {
    fail(r, "lut", key, "expects 6 numbers 'h_min h_max s_min s_max v_min v_max', got " +
                            std::to_string(v.size()));
  }
  for (std::size_t i = 0; i < 6; ++i) {
    const double hi = i < 2 ? 179 : 255;
    if (v[i] != std::floor(v[i]) || v[i] < 0 || v[i] > hi) {
      fail(r, "lut", key, "value " + std::to_string(i + 1) + " = " + std::to_string(v[i]) +
                              " must be an integer in [0, " + std::to_string(int(hi)) +
                              "] (OpenCV 8-bit HSV: H 0..179, S and V 0..255)");
    }
  }
  if (v[2] > v[3] || v[4] > v[5]) fail(r, "lut", key, "needs s_min <= s_max and v_min <= v_max");
  b = {int(v[0]), int(v[1]), int(v[2]), int(v[3]), int(v[4]), int(v[5])};
}

}  // namespace

std::vector<ClassBox> LutParams::boxes() const {
  return {{ColourClass::kWhite, white_hsv},
          {ColourClass::kBlack, black_hsv},
          {ColourClass::kOrange, orange_hsv},
          {ColourClass::kGreen, green_hsv}};
}

void readVisionParams(ConfigReader& r, VisionParams& p) {
  range(r, "lut", "bits_per_channel", p.lut.bits_per_channel, 4, 8);
  readBox(r, "white_hsv", p.lut.white_hsv);
  readBox(r, "black_hsv", p.lut.black_hsv);
  readBox(r, "orange_hsv", p.lut.orange_hsv);
  readBox(r, "green_hsv", p.lut.green_hsv);

  MirrorParams& m = p.mirror;
  range(r, "mirror", "centre_x_px", m.centre_x_px, 0.0, 20000.0);
  range(r, "mirror", "centre_y_px", m.centre_y_px, 0.0, 20000.0);
  range(r, "mirror", "forward_angle_deg", m.forward_angle_deg, -360.0, 360.0);
  r.get("mirror", "mirrored", m.mirrored);
  readList(r, "mirror", "calibration_radius_px", m.calibration_radius_px);
  readList(r, "mirror", "calibration_distance_m", m.calibration_distance_m);
  range(r, "mirror", "polynomial_degree", m.polynomial_degree, 1, 6);
  range(r, "mirror", "max_distance_m", m.max_distance_m, 0.0, 50.0, true);
  if (r.document().hasSection("mirror") || !m.calibration_radius_px.empty()) {
    try {
      MirrorModel check(m);
    } catch (const CalibrationError& e) {
      fail(r, "mirror", "calibration_radius_px", std::string("/ calibration_distance_m: ") + e.what());
    }
  }

  ScanParams& s = p.scan;
  range(r, "scan", "scan_lines", s.scan_lines, 1, 3600);
  range(r, "scan", "radius_min_px", s.radius_min_px, 0.0, 20000.0);
  range(r, "scan", "radius_max_px", s.radius_max_px, s.radius_min_px, 20000.0, true);
  range(r, "scan", "step_px", s.step_px, 0.0, 100.0, true);
  range(r, "scan", "min_green_run", s.min_green_run, 1, 1000);
  range(r, "scan", "min_white_run", s.min_white_run, 1, 1000);
  range(r, "scan", "max_edge_gap", s.max_edge_gap, 0, 1000);
  range(r, "scan", "max_white_width_m", s.max_white_width_m, 0.0, 10.0, true);
  std::vector<double> sectors;
  for (const auto& [f, t] : s.mask_sectors_deg) {
    sectors.push_back(f);
    sectors.push_back(t);
  }
  readList(r, "scan", "mask_sectors_deg", sectors);
  if (sectors.size() % 2 != 0) {
    fail(r, "scan", "mask_sectors_deg", "expects pairs 'from:to' of image angles in degrees");
  }
  s.mask_sectors_deg.clear();
  for (std::size_t i = 0; i + 1 < sectors.size(); i += 2) {
    s.mask_sectors_deg.emplace_back(sectors[i], sectors[i + 1]);
  }
}

}  // namespace pm::vision
