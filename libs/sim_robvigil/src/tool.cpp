#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "pm/cli/command_line.hpp"
#include "pm/sim_robvigil/simulate.hpp"

namespace pm::sim_robvigil {
namespace {

using cli::UsageError;

std::string usage() {
  return "usage: pm-simulate robvigil --map MAP.bt --out DIR [--seconds S] [--people N]\n"
         "                            [--seed K] [--no-planar] [--start X,Y]\n"
         "                            [--sensor tilting|planar|lidar3d] [--speed V] [--bag FILE]\n"
         "       pm-simulate robvigil --help | pm-simulate --version\n";
}

std::string help() {
  return "pm-simulate robvigil: a RobVigil run through an OctoMap building with people,\n"
         "written as DIR/log.rawlog (tilting laser TILT_LASER, planar laser LASER_2D at\n"
         "0.3 m, ODOMETRY, COMPASS) and DIR/truth.tum. docs/robvigil.md.\n\n" +
         usage() +
         "\nOptions:\n"
         "  --seconds S    length of the run, in (0, 3600] (default 60)\n"
         "  --people N     people walking in the building, 0 .. 500 (default 0)\n"
         "  --seed K       random seed, an integer >= 0 (default 1): a seed gives the same log\n"
         "  --no-planar    no planar laser (LASER_2D) in the log\n"
         "  --start X,Y    where the robot starts (free space at its height; default: drawn)\n"
         "  --sensor S     the main sensor: tilting (default: TILT_LASER), planar (LASER_2D\n"
         "                 only) or lidar3d (a VLP-16, LIDAR3D as CObservationPointCloud,\n"
         "                 odometry at 50 Hz; docs/lidar3d.md)\n"
         "  --speed V      the robot's cruise speed in m/s, in (0, 3] (default 0.4)\n"
         "  --bag FILE     also the same run as a ROS 1 bag: /odom, /tf, /tf_static, the\n"
         "                 tilting laser /scan (its frame moving in /tf) or the lidar /points\n"
         "                 (PointCloud2 with per-point time), the planar laser /scan_2d\n"
         "\nExit codes: 0 ok, 1 bad input, 2 bad command line.\n";
}

// An integer option in [lo, hi] (`range` says so in words), as UsageError otherwise.
double integerIn(const std::string& option, const std::string& text, double lo, double hi,
                 const std::string& range) {
  const double v = cli::number(option, text);
  if (v < lo || v > hi || v != std::floor(v)) {
    throw UsageError(option + " must be an integer " + range + ", got " + text);
  }
  return v;
}

struct Options {
  std::string map, dir;
  bool help = false;
  SimParams params;
};

Options parse(int argc, const char* const* argv) {
  Options o;
  SimParams& p = o.params;
  bool no_planar = false;
  std::string sensor = "tilting";
  cli::CommandLine cl;
  cl.flag("--help", &o.help, "-h")
      .option("--map", &o.map)
      .option("--out", &o.dir)
      .flag("--no-planar", &no_planar)
      .option("--sensor", &sensor)
      .option("--bag", &p.bag_path)
      .option("--speed",
              [&p](const std::string& v) {
                p.speed_m_s = cli::number("--speed", v);
                if (!(p.speed_m_s > 0 && p.speed_m_s <= 3.0))
                  throw UsageError("--speed must be in (0, 3] m/s, got " + v);
              })
      .option("--seconds",
              [&p](const std::string& v) {
                p.seconds = cli::number("--seconds", v);
                if (!(p.seconds > 0 && p.seconds <= 3600))
                  throw UsageError("--seconds must be in (0, 3600]");
              })
      .option("--people",
              [&p](const std::string& v) {
                p.people = static_cast<int>(integerIn("--people", v, 0, 500, "0 .. 500"));
              })
      .option("--seed",
              [&p](const std::string& v) {
                p.seed =
                    static_cast<std::uint32_t>(integerIn("--seed", v, 0, 4294967295.0, ">= 0"));
              })
      .option("--start", [&p](const std::string& v) {
        const std::vector<double> xy = cli::numbers("--start", v, 2, "X,Y");
        p.start_x_m = xy[0];
        p.start_y_m = xy[1];
        p.start_given = true;
      });
  cl.parse(argc, argv);
  p.planar_laser = !no_planar;
  if (sensor == "tilting") {
    p.sensor = SimSensor::kTilting;
  } else if (sensor == "planar") {
    p.sensor = SimSensor::kPlanar;
    if (no_planar) throw UsageError("--sensor planar and --no-planar leave no sensor");
  } else if (sensor == "lidar3d") {
    p.sensor = SimSensor::kLidar3D;
  } else {
    throw UsageError("--sensor must be tilting, planar or lidar3d, got " + sensor);
  }
  if (o.help) return o;
  if (o.map.empty()) throw UsageError("--map MAP.bt is required");
  if (o.dir.empty()) throw UsageError("--out DIR is required");
  return o;
}

}  // namespace

int runRobvigilTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    err << "pm-simulate robvigil: " << e.what() << "\n" << usage();
    return 2;
  }
  if (o.help) {
    out << help();
    return 0;
  }
  try {
    std::filesystem::create_directories(o.dir);
    const SimSummary s = simulate(o.map, o.dir, o.params);
    out << "wrote " << o.dir << "/log.rawlog and " << o.dir << "/truth.tum: " << s.scans
        << " scans, " << s.distance_m << " m driven, " << o.params.people << " people, "
        << s.route_area_m2 << " m2 of free space for the route\n";
    return 0;
  } catch (const std::invalid_argument& e) {
    err << "pm-simulate robvigil: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "pm-simulate robvigil: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pm::sim_robvigil
