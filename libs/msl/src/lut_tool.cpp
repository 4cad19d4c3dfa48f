#include "pm/msl/lut_tool.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "pm/cli/command_line.hpp"
#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"
#include "pm/msl/camera.hpp"
#include "pm/msl/lut_file.hpp"

namespace pm::msl {

namespace {

const char* kUsage =
    "usage: pm-lut build --config MSL.ini --out TABLE.lut [--bits 6|7|...] \n"
    "                    [--sample IMAGE.png:LABELS.png ...] [--min-votes N] [--fill-from-boxes]\n"
    "       pm-lut apply --lut TABLE.lut --image IMAGE.png --out CLASSES.png\n"
    "                    [--config MSL.ini --scan-png SCAN.png --points POINTS.csv]\n"
    "       pm-lut info TABLE.lut\n"
    "       pm-lut calibrate --marks MARKS.csv [--degree D] [--max-distance M]\n"
    "build: the colour table from the HSV boxes of the config's [lut] section, or from\n"
    "  labelled samples (LABELS.png: one channel, 0 unknown 1 green 2 white 3 orange\n"
    "  4 black, 255 not labelled); --fill-from-boxes gives cells no sample hit the boxes' class.\n"
    "apply: the class image as a PNG in display colours; with --config also the scan lines,\n"
    "  transitions and points over the image (--scan-png) and the points (--points, CSV in\n"
    "  the robot frame).\n"
    "info: the table's header and cells per class.\n"
    "calibrate: fits the mirror model to marks (CSV 'radius_px,distance_m' per line) and\n"
    "  prints the [mirror] lines for the config; a non-monotonic calibration is an error.\n";

using Args = std::map<std::string, std::vector<std::string>>;

// The subcommand's options through the shared parser: values collected per option
// (--sample may repeat), positional words under "".
void parseArgs(int argc, const char* const* argv, const std::vector<std::string>& options,
               const std::vector<std::string>& flags, bool positional, Args& a) {
  cli::CommandLine cl;
  for (const std::string& o : options) cl.option(o, [&a, o](const std::string& v) { a[o].push_back(v); });
  std::unique_ptr<bool[]> set(new bool[flags.size() + 1]());
  for (std::size_t i = 0; i < flags.size(); ++i) cl.flag(flags[i], &set[i]);
  if (positional) cl.positional([&a](const std::string& v) { a[""].push_back(v); });
  cl.parse(argc, argv);
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (set[i]) a[flags[i]].push_back("1");
  }
}

std::string one(const Args& a, const std::string& k, const std::string& def = "") {
  const auto it = a.find(k);
  return it == a.end() || it->second.empty() ? def : it->second.back();
}

int intArg(const std::string& s, const std::string& name, int lo, int hi) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || v < lo || v > hi) {
    throw std::invalid_argument(name + " must be an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "], got '" + s + "'");
  }
  return v;
}

vision::VisionParams readConfig(const std::string& path) {
  pm::io::ConfigReader r(pm::io::IniDocument::load(path));
  vision::VisionParams p;
  readVisionParams(r, p);  // other sections belong to pm-localize's stages
  return p;
}

cv::Mat readImage(const std::string& path, int flags) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw pm::io::InputError(path, "", "cannot read the image (missing or not an image)");
  return m;
}

void writePng(const std::string& path, const cv::Mat& img) {
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", img, bytes)) throw pm::io::InputError(path, "", "cannot encode the PNG");
  pm::io::writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

int buildCmd(const Args& a, std::ostream& out) {
  const std::string cfg = one(a, "--config"), dst = one(a, "--out");
  if (dst.empty()) throw std::invalid_argument("build needs --out TABLE.lut");
  vision::LutParams lp;
  if (!cfg.empty()) lp = readConfig(cfg).lut;
  if (a.count("--bits")) lp.bits_per_channel = intArg(one(a, "--bits"), "--bits", 4, 8);
  vision::ColourLut lut(lp.bits_per_channel);
  if (a.count("--sample")) {
    std::vector<vision::LabelledSample> samples;
    for (const std::string& s : a.at("--sample")) {
      const auto colon = s.rfind(':');
      if (colon == std::string::npos) throw std::invalid_argument("--sample expects IMAGE.png:LABELS.png, got " + s);
      vision::LabelledSample ls;
      ls.image = readImage(s.substr(0, colon), cv::IMREAD_COLOR);
      ls.labels = readImage(s.substr(colon + 1), cv::IMREAD_UNCHANGED);
      if (ls.labels.type() != CV_8UC1) {
        throw pm::io::InputError(s.substr(colon + 1), "", "labels must be a one-channel 8-bit PNG, got " +
                                                              cv::typeToString(ls.labels.type()));
      }
      samples.push_back(ls);
    }
    const int votes = a.count("--min-votes") ? intArg(one(a, "--min-votes"), "--min-votes", 1, 1000000) : 1;
    lut = vision::ColourLut::fromSamples(samples, lp.bits_per_channel, votes,
                                         a.count("--fill-from-boxes") ? lp.boxes() : std::vector<vision::ClassBox>{});
    out << "built from " << samples.size() << " labelled sample(s)\n";
  } else {
    if (cfg.empty()) throw std::invalid_argument("build needs --config (HSV boxes) or --sample");
    lut = vision::ColourLut::fromHsvBoxes(lp.boxes(), lp.bits_per_channel);
    out << "built from the HSV boxes of " << cfg << "\n";
  }
  writeLutFile(dst, lut);
  const auto h = lut.histogram();
  out << "wrote " << dst << ": " << lut.size() << " cells (" << lut.bits() << " bits per channel);";
  for (int c = 0; c < vision::kClassCount; ++c) out << " " << toString(vision::ColourClass(c)) << " " << h[std::size_t(c)];
  out << "\n";
  return 0;
}

int applyCmd(const Args& a, std::ostream& out) {
  const std::string lutp = one(a, "--lut"), imgp = one(a, "--image"), dst = one(a, "--out");
  if (lutp.empty() || imgp.empty() || dst.empty()) throw std::invalid_argument("apply needs --lut, --image and --out");
  const vision::ColourLut lut = readLutFile(lutp);
  const cv::Mat img = readImage(imgp, cv::IMREAD_COLOR);
  cv::Mat classes;
  lut.segment(img, classes);
  writePng(dst, vision::drawClassImage(classes));
  out << "wrote " << dst << " (" << img.cols << "x" << img.rows << ")\n";
  if (a.count("--scan-png") || a.count("--points")) {
    const std::string cfg = one(a, "--config");
    if (cfg.empty()) throw std::invalid_argument("--scan-png and --points need --config (the [mirror] and [scan] sections)");
    MslCamera cam(readConfig(cfg), lut);
    const vision::ScanResult& r = cam.process(img);
    out << r.transitions.size() << " transitions on " << r.lines_used << " scan lines";
    if (r.transitions.empty()) out << " (no line seen: a tracker only predicts on such a frame)";
    out << "\n";
    if (a.count("--scan-png")) {
      writePng(one(a, "--scan-png"), vision::drawScan(img, *cam.scanLines(), r));
      out << "wrote " << one(a, "--scan-png") << "\n";
    }
    if (a.count("--points")) {
      std::ostringstream csv;
      csv << "line,radius_px,distance_m,x_m,y_m\n";
      for (const auto& t : r.transitions) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%d,%.2f,%.4f,%.4f,%.4f\n", t.line, t.radius_px, t.distance_m,
                      t.robot.x(), t.robot.y());
        csv << buf;
      }
      pm::io::writeFileAtomically(one(a, "--points"), csv.str());
      out << "wrote " << one(a, "--points") << "\n";
    }
  }
  return 0;
}

int infoCmd(const Args& a, std::ostream& out) {
  if (!a.count("") || a.at("").size() != 1) throw std::invalid_argument("info takes one TABLE.lut");
  const std::string path = a.at("")[0];
  const vision::ColourLut lut = readLutFile(path);
  const auto h = lut.histogram();
  out << path << ": colour LUT version 1, 8-bit BGR, " << lut.bits() << " bits per channel ("
      << (1 << lut.bits()) << "^3 = " << lut.size() << " cells), checksum ok\n";
  for (int c = 0; c < vision::kClassCount; ++c) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "  %-8s %9zu cells (%5.1f %%)\n", toString(vision::ColourClass(c)),
                  h[std::size_t(c)], 100.0 * double(h[std::size_t(c)]) / double(lut.size()));
    out << buf;
  }
  return 0;
}

int calibrateCmd(const Args& a, std::ostream& out) {
  const std::string path = one(a, "--marks");
  if (path.empty()) throw std::invalid_argument("calibrate needs --marks MARKS.csv");
  std::ifstream in(path);
  if (!in) throw pm::io::InputError(path, "", "cannot open the marks file");
  vision::MirrorParams m;
  if (a.count("--degree")) m.polynomial_degree = intArg(one(a, "--degree"), "--degree", 1, 6);
  if (a.count("--max-distance")) {
    m.max_distance_m = std::stod(one(a, "--max-distance"));
    if (!(m.max_distance_m > 0 && m.max_distance_m <= 50)) throw std::invalid_argument("--max-distance must be in (0, 50] m");
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    for (char& c : line) {
      if (c == ',' || c == ';') c = ' ';
    }
    std::istringstream s(line);
    double r = 0, d = 0;
    std::string rest;
    if (!(s >> r >> d) || (s >> rest)) {
      // a header line of words is allowed first
      if (m.calibration_radius_px.empty() && line.find_first_of("0123456789") == std::string::npos) continue;
      throw pm::io::InputError(path, "line " + std::to_string(n), "expected 'radius_px,distance_m'");
    }
    m.calibration_radius_px.push_back(r);
    m.calibration_distance_m.push_back(d);
  }
  try {
    const vision::MirrorModel model(m);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu marks, degree %d, rms %.4f m; max_distance_m %.2f reached at %.1f px\n",
                  m.calibration_radius_px.size(), m.polynomial_degree, model.fitRmsM(), m.max_distance_m,
                  model.maxUsedRadiusPx());
    out << buf << "  radius_px  distance_m  fitted_m  residual_m\n";
    for (std::size_t i = 0; i < m.calibration_radius_px.size(); ++i) {
      const double f = model.distance(m.calibration_radius_px[i]);
      std::snprintf(buf, sizeof buf, "  %9.2f  %10.3f  %8.3f  %+10.4f\n", m.calibration_radius_px[i],
                    m.calibration_distance_m[i], f, f - m.calibration_distance_m[i]);
      out << buf;
    }
    std::ostringstream r, d;
    for (std::size_t i = 0; i < m.calibration_radius_px.size(); ++i) {
      r << (i ? ", " : "") << m.calibration_radius_px[i];
      d << (i ? ", " : "") << m.calibration_distance_m[i];
    }
    out << "\n[mirror]\ncalibration_radius_px  = " << r.str() << "\ncalibration_distance_m = " << d.str()
        << "\npolynomial_degree      = " << m.polynomial_degree << "\nmax_distance_m         = " << m.max_distance_m
        << "\n";
  } catch (const vision::CalibrationError& e) {
    throw pm::io::InputError(path, "", e.what());
  }
  return 0;
}

}  // namespace

int runLutTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    (argc < 2 ? err : out) << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  Args a;
  try {
    if (cmd == "build") {
      parseArgs(argc - 1, argv + 1, {"--config", "--out", "--bits", "--sample", "--min-votes"},
                {"--fill-from-boxes"}, false, a);
    } else if (cmd == "apply") {
      parseArgs(argc - 1, argv + 1, {"--lut", "--image", "--out", "--config", "--scan-png", "--points"}, {},
                false, a);
    } else if (cmd == "info") {
      parseArgs(argc - 1, argv + 1, {}, {}, true, a);
    } else if (cmd == "calibrate") {
      parseArgs(argc - 1, argv + 1, {"--marks", "--degree", "--max-distance"}, {}, false, a);
    }
  } catch (const cli::UsageError& e) {
    err << "pm-lut " << cmd << ": " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    if (cmd == "build") return buildCmd(a, out);
    if (cmd == "apply") return applyCmd(a, out);
    if (cmd == "info") return infoCmd(a, out);
    if (cmd == "calibrate") return calibrateCmd(a, out);
    err << "pm-lut: unknown command '" << cmd << "'\n" << kUsage;
    return 2;
  } catch (const pm::io::InputError& e) {
    err << "pm-lut " << cmd << ": " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    err << "pm-lut " << cmd << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "pm-lut " << cmd << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pm::msl
