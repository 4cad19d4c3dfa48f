// Odometry and sensor faults injected into the real Radish logs (docs/odometry-faults.md):
// each fault at 20 places of Intel and FR079, the log written back as CARMEN and run
// through pm-localize exactly as docs/accuracy.md runs the clean logs. The tracker must
// stay within 0.3 m of the SLAM-corrected reference through every fault and never go
// LOST. Fixed seeds; the places are spread over the whole log.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "pm/common/pose.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/io/ini.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm_test_util.hpp"

namespace pm::localize_test {
namespace {

const std::string kRadish = std::string(PM_SHARED_DATASETS) + "/radish/";
const std::string kConfig = std::string(PM_SOURCE_DIR) + "/configs/radish.ini";

enum class Fault { kStall, kJump, kSlip, kDrop, kPhantom };

const char* name(Fault f) {
  switch (f) {
    case Fault::kStall: return "stall";
    case Fault::kJump: return "jump";
    case Fault::kSlip: return "slip";
    case Fault::kDrop: return "drop";
    case Fault::kPhantom: return "phantom";
  }
  return "?";
}

// 20 scan indices spread over [5 %, 95 %] of the log, each jittered by a quarter of the
// spacing (fixed seed), so the faults meet straight runs, turns and doorways alike. A
// place is moved on until the clean run tracked (used its match) from 2 s before it to
// 6 s after: where even the clean run is blind (the Intel log's last minutes have 127
// such steps) a fault meets dead reckoning, which no rule about the odometry can help;
// those places would measure the odometry, not the fault handling.
std::vector<std::size_t> places(const std::vector<double>& t, const std::vector<char>& tracked,
                                std::uint32_t seed) {
  const std::size_t scans = t.size();
  std::mt19937 rng(seed);
  const double lo = 0.05 * scans, hi = 0.95 * scans, step = (hi - lo) / 20.0;
  std::uniform_real_distribution<double> jitter(-0.25 * step, 0.25 * step);
  const auto clean = [&](std::size_t i) {
    for (std::size_t j = i; j > 0 && t[j] > t[i] - 2.0; --j) {
      if (!tracked[j]) return false;
    }
    for (std::size_t j = i; j < scans && t[j] < t[i] + 6.0; ++j) {
      if (!tracked[j]) return false;
    }
    return true;
  };
  std::vector<std::size_t> out;
  for (int k = 0; k < 20; ++k) {
    auto i = static_cast<std::size_t>(lo + (k + 0.5) * step + jitter(rng));
    while (i + 1 < scans && !clean(i)) ++i;
    out.push_back(i);
  }
  return out;
}

std::string num(double v, const char* f = "%.6f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string flaser(const carmen::CarmenLaser& l) {
  std::string s = "FLASER " + std::to_string(l.ranges.size());
  for (const float r : l.ranges) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, r);
    s += " " + std::string(buf, res.ptr);
  }
  for (const Pose2D& p : {l.laser_pose, l.robot_pose}) {
    s += " " + num(p.x) + " " + num(p.y) + " " + num(p.theta);
  }
  return s + " " + num(l.ipc_ts) + " faults " + num(l.logger_ts) + "\n";
}

// Sets the odometry (robot) pose of a laser line, keeping its mounting.
void setOdometry(carmen::CarmenLaser& l, const Pose2D& odom) {
  const Pose2D mount = between(l.robot_pose, l.laser_pose);
  l.robot_pose = odom;
  l.laser_pose = compose(odom, mount);
}

std::vector<carmen::CarmenLaser> frontLasers(const carmen::CarmenLog& log) {
  std::vector<carmen::CarmenLaser> in;
  for (const carmen::CarmenLaser& l : log.lasers) {
    if (l.kind == carmen::CarmenLaser::Kind::kFront) in.push_back(l);
  }
  return in;
}

// The raw log's front lasers with `fault` injected at each place.
std::vector<carmen::CarmenLaser> inject(const carmen::CarmenLog& log, Fault fault,
                                    const std::vector<char>& tracked, std::uint32_t seed) {
  const std::vector<carmen::CarmenLaser> in = frontLasers(log);
  std::vector<double> times;
  for (const carmen::CarmenLaser& l : in) times.push_back(l.ipc_ts);
  const std::vector<std::size_t> at = places(times, tracked, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<char> start(in.size(), 0);
  for (std::size_t i : at) start[i] = 1;
  std::vector<carmen::CarmenLaser> out;
  // Odometry as increments, so a fault changes the motion from its place on and the
  // odometry frame carries the effect on, as a real odometry would.
  Pose2D odom = in.front().robot_pose;
  double window_end = -INFINITY;  // log time until which the current fault lasts
  Pose2D frozen;
  std::size_t drop_left = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    carmen::CarmenLaser l = in[i];
    const double t = l.ipc_ts;
    Pose2D inc = i == 0 ? Pose2D{} : between(in[i - 1].robot_pose, in[i].robot_pose);
    if (start[i]) {
      switch (fault) {
        case Fault::kStall: window_end = t + 0.5 + 1.5 * unit(rng); frozen = odom; break;
        case Fault::kSlip: window_end = t + 3.0; break;
        case Fault::kPhantom: window_end = t + 3.0; break;
        case Fault::kDrop: drop_left = 10; break;
        case Fault::kJump: {
          // 0.5 m and 90 deg that never happened, in a random direction and turn sign.
          const double a = 2.0 * kPi * unit(rng), s = unit(rng) < 0.5 ? -1.0 : 1.0;
          inc = compose(inc, Pose2D{0.5 * std::cos(a), 0.5 * std::sin(a), s * 0.5 * kPi});
          break;
        }
      }
    }
    const bool in_window = t < window_end;
    if (fault == Fault::kSlip && in_window) {  // the wheels turn, 20 % of it is lost
      inc.x *= 0.8;
      inc.y *= 0.8;
    }
    odom = compose(odom, inc);
    if (fault == Fault::kStall) {
      // Frozen while the robot moves, then the accumulated motion in one step.
      setOdometry(l, in_window ? frozen : odom);
    } else {
      setOdometry(l, odom);
    }
    if (fault == Fault::kPhantom && in_window) {
      // 30 % of the beams: random beams of the front half-plane of the scan (the front
      // 90 deg of a 180 deg SICK hold 50 % of the beams; 60 % of those), returns 0.5-2 m.
      const std::size_t n = l.ranges.size();
      for (std::size_t b = n / 4; b < n - n / 4; ++b) {
        if (unit(rng) < 0.6) l.ranges[b] = static_cast<float>(0.5 + 1.5 * unit(rng));
      }
    }
    if (drop_left > 0) {
      --drop_left;
      continue;
    }
    out.push_back(std::move(l));
  }
  return out;
}

struct Outcome {
  double max_m = NAN, mean_m = NAN, nees = NAN;
  double matched = 0, unmatched = 0, lost = 0, doubted = 0, distrusted = 0;
};

double number(const io::IniDocument& doc, const std::string& section, const std::string& key) {
  const auto* e = doc.find(section, key);
  EXPECT_NE(e, nullptr) << "[" << section << "] " << key;
  return e ? std::stod(e->value) : NAN;
}

class RadishFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = test::makeTempDir("faults"); }

  // Map from the corrected log (built once per log), faulted raw log through the tool.
  static Outcome run(const std::string& raw, const std::string& corrected, Fault fault,
                     std::uint32_t seed) {
    const std::string map = dir_ + "/" + raw + ".pmmap";
    if (!test::fileExists(map)) {
      const test::ToolRun b = test::runTool(mapbuild::runMapBuildTool, "pm-map-build",
                                            {kRadish + corrected, "--out", map, "--quiet"});
      EXPECT_EQ(b.code, 0) << b.err;
    }
    static std::map<std::string, carmen::CarmenLog> logs;
    static std::map<std::string, std::vector<char>> tracked;  // per scan, in the clean run
    if (!logs.count(raw)) logs[raw] = carmen::readCarmenLog(kRadish + raw);
    const carmen::CarmenLog& log = logs[raw];
    EXPECT_TRUE(log.error.empty()) << log.error;
    std::string params;
    for (const auto& [k, v] : log.params) params += "PARAM " + k + " " + v + " faults 0\n";
    const auto localize = [&](const std::string& path, const std::vector<carmen::CarmenLaser>& ls) {
      std::string text = params;
      for (const carmen::CarmenLaser& l : ls) text += flaser(l);
      test::writeFile(path, text);
      const test::ToolRun r = test::runTool(
          localize_tool::runLocalizeTool, "pm-localize",
          {"--map", map, "--log", path, "--config", kConfig, "--init", "0,0,0", "--out",
           path + ".tum", "--steps", path + ".csv", "--reference", kRadish + corrected,
           "--summary", path + ".ini", "--quiet"});
      EXPECT_EQ(r.code, 0) << r.err;
    };
    if (!tracked.count(raw)) {
      const std::string clean = dir_ + "/" + raw + "-clean.clf";
      localize(clean, frontLasers(log));
      std::istringstream csv(test::readFile(clean + ".csv"));
      std::string row;
      std::getline(csv, row);  // header
      while (std::getline(csv, row)) tracked[raw].push_back(row.find(",TRACKING,") != std::string::npos);
      report(raw, "clean", io::IniDocument::load(clean + ".ini"));
    }
    const std::string path = dir_ + "/" + raw + "-" + name(fault) + ".clf";
    localize(path, inject(log, fault, tracked[raw], seed));
    const std::string summary = path + ".ini";
    return report(raw, name(fault), io::IniDocument::load(summary));
  }

  static Outcome report(const std::string& raw, const char* what, const io::IniDocument& s) {
    Outcome o;
    o.max_m = number(s, "accuracy", "position_max_m");
    o.mean_m = number(s, "accuracy", "position_mean_m");
    o.nees = number(s, "accuracy", "nees_mean");
    o.matched = number(s, "accuracy", "matched");
    o.unmatched = number(s, "accuracy", "unmatched");
    o.lost = number(s, "run", "lost");
    o.doubted = number(s, "run", "odometry_doubted");
    o.distrusted = number(s, "run", "odometry_distrusted");
    std::printf("%s %s: max %.3f m, mean %.4f m, NEES %.2f, %g/%g keyframes, %g LOST steps, "
                "odometry doubted %g, distrusted %g\n",
                raw.c_str(), what, o.max_m, o.mean_m, o.nees, o.matched,
                o.matched + o.unmatched, o.lost, o.doubted, o.distrusted);
    return o;
  }

  static void expectThroughEveryFault(const Outcome& o, double keyframes, double may_lose,
                                      double max_m = 0.30) {
    EXPECT_LE(o.max_m, max_m);  // issue 13: within 0.3 m of the reference through every fault
    EXPECT_EQ(o.lost, 0.0) << "a LOST here is a wrong LOST: the robot never was lost";
    // Dropped scans take their keyframes with them; changed ranges change the scan's
    // fingerprint (then time alone pairs): no more than that may go unpaired.
    EXPECT_GE(o.matched, keyframes - may_lose);
  }

  static std::string dir_;
};
std::string RadishFaults::dir_;

constexpr double kIntelKeyframes = 910, kFr079Keyframes = 4791;

// One test per log, so the map and the log are read once for its five faults (each
// run is about 13,600 Intel or 4,900 FR079 steps).
TEST_F(RadishFaults, IntelStaysWithin30cmThroughEveryFault) {
  std::uint32_t seed = 130;
  for (const Fault f : {Fault::kStall, Fault::kJump, Fault::kSlip, Fault::kDrop, Fault::kPhantom}) {
    SCOPED_TRACE(name(f));
    expectThroughEveryFault(run("intel.clf.bz2", "intel-corrected.log.gz", f, ++seed),
                            kIntelKeyframes, f == Fault::kDrop ? 20 * 10 : 0);
  }
}

TEST_F(RadishFaults, Fr079StaysWithin30cmThroughEveryFault) {
  std::uint32_t seed = 230;
  for (const Fault f : {Fault::kStall, Fault::kJump, Fault::kSlip, Fault::kDrop, Fault::kPhantom}) {
    SCOPED_TRACE(name(f));
    expectThroughEveryFault(run("fr079.clf.bz2", "freiburg-079-corrected.log.gz", f, ++seed),
                            kFr079Keyframes, f == Fault::kDrop ? 20 * 10 : 0);
  }
}

}  // namespace
}  // namespace pm::localize_test
