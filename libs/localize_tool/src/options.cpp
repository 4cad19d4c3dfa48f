#include "pm/localize_tool/options.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace pm::localize_tool {

const char* const kUsage =
    "usage: pm-localize --map MAP.pmmap --log LOG --out TRAJ.tum [options]\n"
    "\n"
    "Position Tracking (EKF + Perfect Match) over a recorded log, from --init or, with\n"
    "--global, from no start pose at all (Initial Position Computation); a robot whose\n"
    "match stays bad goes LOST and localises itself again.\n"
    "  --map FILE          map built by pm-map-build (.pmmap)\n"
    "  --log FILE          MRPT .rawlog, or CARMEN .clf/.log (optionally .gz/.bz2)\n"
    "  --out FILE          trajectory, TUM format: one line per laser scan processed\n"
    "                      (CARMEN: t is the scan's ipc timestamp)\n"
    "  --config FILE       INI file (configs/*.ini); unknown keys are errors\n"
    "  --init x,y,yaw_deg  start pose in the map frame (default 0,0,0)\n"
    "  --global            no start pose: global localisation by hypotheses (METHOD 4);\n"
    "                      the TUM file holds no pose while initialising\n"
    "  --compass SPEC      none | log (a rawlog's IMU yaw; the default when the log has\n"
    "                      one) | reference:REF (readings made from a reference with the\n"
    "                      [compass] noise, bias and bursts: a test aid)\n"
    "  --hypotheses FILE   per cycle and hypothesis: id, pose, cost, score, state\n"
    "  --start-scan N      begin at the N-th laser scan of the log (0-based)\n"
    "  --sensor LABEL      which laser of a rawlog with several\n"
    "  --steps FILE        per-step CSV: times, pose, sigmas, cost, points, inliers,\n"
    "                      iterations, match time, state (INITIALISING, TRACKING,\n"
    "                      PREDICT_ONLY, LOST)\n"
    "  --reference FILE    TUM file or SLAM-corrected CARMEN log: prints the errors\n"
    "                      and the relative error between consecutive reference poses\n"
    "  --relations FILE    Kuemmerle et al. 2009 relations file (t1 t2 x y z roll pitch\n"
    "                      yaw, t = the TUM t): relative translation / rotation error\n"
    "  --report DIR        PNG plots: the trajectories over the map, with --global the\n"
    "                      hypotheses at start and convergence and the survivors' cost\n"
    "                      and score at the decision, and with\n"
    "                      --reference, position and heading error against distance\n"
    "                      travelled (the paper's Figs. 16-17 / 24-25)\n"
    "  --summary FILE      the summary as an INI file ([run], [timing], [accuracy],\n"
    "                      [relations]) for scripts\n"
    "  --quiet             no progress bar\n"
    "  --help              this text\n"
    "exit codes: 0 done, 1 bad input (file, config, reference), 2 bad command line,\n"
    "3 partial: the log broke off; the outputs hold the steps before it and are valid\n";

namespace {

std::vector<double> parseNumbers(const std::string& s, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x)) {
      throw UsageError(what + ": '" + s + "' is not a comma-separated list of numbers");
    }
    v.push_back(x);
  }
  return v;
}

}  // namespace

CompassSpec parseCompassSpec(const std::string& text) {
  CompassSpec s;
  const std::string prefix = "reference:";
  if (text == "none") {
    s.kind = CompassSpec::Kind::kNone;
  } else if (text == "log") {
    s.kind = CompassSpec::Kind::kLog;
  } else if (text.rfind(prefix, 0) == 0 && text.size() > prefix.size()) {
    s.kind = CompassSpec::Kind::kReference;
    s.reference = text.substr(prefix.size());
  } else {
    throw std::invalid_argument("--compass: expected none, log or reference:FILE, got '" + text +
                                "'");
  }
  return s;
}

Options parseOptions(int argc, const char* const* argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--map") {
      o.map = value();
    } else if (a == "--log") {
      o.log = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--steps") {
      o.steps = value();
    } else if (a == "--reference") {
      o.reference = value();
    } else if (a == "--global") {
      o.global = true;
    } else if (a == "--compass") {
      o.compass = value();
      try {
        parseCompassSpec(o.compass);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--compass: ") + e.what());
      }
    } else if (a == "--hypotheses") {
      o.hypotheses = value();
    } else if (a == "--relations") {
      o.relations = value();
    } else if (a == "--report") {
      o.report = value();
    } else if (a == "--summary") {
      o.summary = value();
    } else if (a == "--sensor") {
      o.sensor = value();
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--init") {
      const auto v = parseNumbers(value(), "--init");
      if (v.size() != 3) throw UsageError("--init takes x,y,yaw_deg");
      o.init = {v[0], v[1], deg2rad(v[2])};
    } else if (a == "--start-scan") {
      const std::string value_text = value();
      const auto v = parseNumbers(value_text, "--start-scan");
      // Range first: a float -> integer conversion out of range is UB (1e30).
      if (v.size() != 1 || !(v[0] >= 0 && v[0] <= 1e12) || v[0] != std::floor(v[0])) {
        throw UsageError("--start-scan takes a scan index in [0, 1e12] (0-based), got " + value_text);
      }
      o.start_scan = static_cast<long>(v[0]);
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (o.help) return o;
  if (o.map.empty()) throw UsageError("--map is required");
  if (o.log.empty()) throw UsageError("--log is required");
  if (o.out.empty()) throw UsageError("--out is required");

  return o;
}

}  // namespace pm::localize_tool
