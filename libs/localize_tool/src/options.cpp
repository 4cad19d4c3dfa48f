#include "pm/localize_tool/options.hpp"

#include <vector>

#include "pm/io/number.hpp"

namespace pm::localize_tool {

const char* const kUsage =
    "usage: pm-localize --map MAP.pmmap --log LOG --out TRAJ.tum [options]\n"
    "\n"
    "Position Tracking (EKF + Perfect Match) over a recorded log, from --init or, with\n"
    "--global, from no start pose at all (Initial Position Computation); a robot whose\n"
    "match stays bad goes LOST and localises itself again. One of --init and --global\n"
    "is required.\n"
    "  --map FILE          map built by pm-map-build (.pmmap)\n"
    "  --log FILE          MRPT .rawlog, CARMEN .clf/.log (optionally .gz/.bz2), or a\n"
    "                      ROS bag: ROS 1 .bag, ROS 2 bag folder, .db3 or .mcap\n"
    "                      (ROS: t is the scan's header stamp)\n"
    "  --out FILE          trajectory, TUM format: one line per laser scan processed\n"
    "                      (CARMEN: t is the scan's ipc timestamp)\n"
    "  --config FILE       INI file (configs/*.ini); unknown keys are errors\n"
    "  --init x,y,yaw_deg  start pose in the map frame\n"
    "  --init FILE.tum     start at the first pose of a TUM file (e.g. a simulator's truth)\n"
    "  --global            no start pose: global localisation by hypotheses (METHOD 4);\n"
    "                      the TUM file holds no pose while initialising\n"
    "  --compass SPEC      none | log (a rawlog's IMU yaw; the default when the log has\n"
    "                      one) | reference:REF (readings made from a reference with the\n"
    "                      [compass] noise, bias and bursts: a test aid)\n"
    "  --hypotheses FILE   per cycle and hypothesis: id, pose, cost, score, state\n"
    "  --lut FILE          MSL camera: the colour table (pm-lut build); default: built\n"
    "                      from the config's [lut] HSV boxes\n"
    "  --site-map NAME=FILE  a pm-robot session's SWITCH_MAP: the map its [maps] named\n"
    "                      NAME (or a recorded map path NAME read from FILE instead);\n"
    "                      repeatable\n"
    "  --start-scan N      begin at the N-th laser scan of the log (0-based)\n"
    "  --sensor LABEL      which laser of a rawlog with several\n"
    "  --scan-topic T      ROS bag: the LaserScan topic (default /scan, else the only one)\n"
    "  --odom-topic T      ROS bag: the Odometry topic (default /odom)\n"
    "  --odom-frame F      ROS bag: odometry from tf F -> base frame instead of a topic\n"
    "  --base-frame F      ROS bag: the robot frame (default: the Odometry's child frame,\n"
    "                      else base_link); the laser mounting is tf F -> scan frame\n"
    "  --list-topics       print the bag's topics, types and message counts, and stop\n"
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
    "  --whole-log         read the whole log before the first step (CARMEN logs are\n"
    "                      otherwise read on a second thread while tracking runs)\n"
    "  --quiet             no progress bar\n"
    "  --help              this text\n"
    "  --version           the version, the git commit and the libraries built with\n"
    "exit codes: 0 done, 1 bad input (file, config, reference), 2 bad command line,\n"
    "3 partial: the log broke off; the outputs hold the steps before it and are valid\n";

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
    throw std::invalid_argument("expected none, log or reference:FILE, got '" + text + "'");
  }
  return s;
}

Options parseOptions(int argc, const char* const* argv) {
  Options o;
  cli::CommandLine cl;
  cl.flag("--help", &o.help, "-h")
      .option("--map", &o.map)
      .option("--log", &o.log)
      .option("--out", &o.out)
      .option("--config", &o.config)
      .option("--steps", &o.steps)
      .option("--reference", &o.reference)
      .flag("--global", &o.global)
      .option("--compass",
              [&o](const std::string& v) {
                o.compass = v;
                try {
                  parseCompassSpec(v);
                } catch (const std::invalid_argument& e) {
                  throw UsageError(std::string("--compass: ") + e.what());
                }
              })
      .option("--hypotheses", &o.hypotheses)
      .option("--lut", &o.lut)
      .option("--relations", &o.relations)
      .option("--report", &o.report)
      .option("--summary", &o.summary)
      .option("--sensor", &o.sensor)
      .option("--scan-topic", &o.scan_topic)
      .option("--odom-topic", &o.odom_topic)
      .option("--odom-frame", &o.odom_frame)
      .option("--base-frame", &o.base_frame)
      .flag("--list-topics", &o.list_topics)
      .flag("--quiet", &o.quiet)
      .flag("--whole-log", &o.whole_log)
      .option("--init",
              [&o](const std::string& v) {
                // A value with a comma is a pose; anything else names a TUM file, read
                // with the other inputs (loadInputs) so its errors name the file.
                if (v.find(',') == std::string::npos) {
                  o.init_file = v;
                  return;
                }
                const std::vector<double> p = cli::numbers("--init", v, 3, "x,y,yaw_deg");
                o.init = Pose2D{p[0], p[1], deg2rad(p[2])};
              })
      .option("--site-map",
              [&o](const std::string& v) {
                const std::size_t eq = v.find('=');
                if (eq == 0 || eq == std::string::npos || eq + 1 == v.size()) {
                  throw UsageError("--site-map takes NAME=FILE, got '" + v + "'");
                }
                if (!o.site_maps.emplace(v.substr(0, eq), v.substr(eq + 1)).second) {
                  throw UsageError("--site-map " + v.substr(0, eq) + " is given twice");
                }
              })
      .option("--start-scan", [&o](const std::string& v) {
        // An integer parse, not a float cast: 1e30 -> long would be undefined behaviour.
        if (!io::parseInteger(v, o.start_scan) || o.start_scan < 0 || o.start_scan > 1000000000000L) {
          throw UsageError("--start-scan takes a scan index in [0, 1e12] (0-based), got " + v);
        }
      });
  cl.parse(argc, argv);
  if (o.help) return o;
  if (o.list_topics) {
    if (o.log.empty()) throw UsageError("--list-topics needs --log BAG");
    return o;
  }
  if (o.map.empty()) throw UsageError("--map is required");
  if (o.log.empty()) throw UsageError("--log is required");
  if (o.out.empty()) throw UsageError("--out is required");
  const bool init = o.init || !o.init_file.empty();
  if (init && o.global) throw UsageError("--init and --global exclude each other");
  if (!init && !o.global) {
    throw UsageError("no start pose: give --init x,y,yaw_deg (or --init FILE.tum, its first "
                     "pose), or --global to localise without one");
  }
  return o;
}

}  // namespace pm::localize_tool
