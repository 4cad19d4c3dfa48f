#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "pm/sim_robvigil/simulate.hpp"

namespace pm::sim_robvigil {
namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string usage() {
  return "usage: pm-simulate robvigil --map MAP.bt --out DIR [--seconds S] [--people N]\n"
         "                            [--seed K] [--no-planar] [--start X,Y]\n";
}

double number(const std::string& opt, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || errno || end != text.c_str() + text.size() || !std::isfinite(v)) {
    throw UsageError(opt + ": expected a number, got \"" + text + "\"");
  }
  return v;
}

}  // namespace

int runRobvigilTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  std::string map, dir;
  SimParams p;
  try {
    std::vector<std::string> a(argv + 1, argv + argc);
    for (std::size_t i = 0; i < a.size(); ++i) {
      auto value = [&]() -> std::string {
        if (i + 1 >= a.size()) throw UsageError(a[i] + " needs a value");
        return a[++i];
      };
      if (a[i] == "--help" || a[i] == "-h") {
        out << "pm-simulate robvigil: a RobVigil run through an OctoMap building with people,\n"
               "written as DIR/log.rawlog (tilting laser TILT_LASER, planar laser LASER_2D at\n"
               "0.3 m, ODOMETRY, COMPASS) and DIR/truth.tum. docs/robvigil.md.\n\n"
            << usage();
        return 0;
      } else if (a[i] == "--map") {
        map = value();
      } else if (a[i] == "--out") {
        dir = value();
      } else if (a[i] == "--seconds") {
        p.seconds = number(a[i], value());
        if (!(p.seconds > 0 && p.seconds <= 3600)) throw UsageError("--seconds must be in (0, 3600]");
      } else if (a[i] == "--people") {
        const double n = number(a[i], value());
        if (n < 0 || n > 500 || n != std::floor(n)) throw UsageError("--people must be an integer 0 .. 500");
        p.people = static_cast<int>(n);
      } else if (a[i] == "--seed") {
        const double s = number(a[i], value());
        if (s < 0 || s > 4294967295.0 || s != std::floor(s)) throw UsageError("--seed must be an integer >= 0");
        p.seed = static_cast<std::uint32_t>(s);
      } else if (a[i] == "--no-planar") {
        p.planar_laser = false;
      } else if (a[i] == "--start") {
        const std::string v = value();
        const auto c = v.find(',');
        if (c == std::string::npos) throw UsageError("--start: expected X,Y");
        p.start_x_m = number(a[i], v.substr(0, c));
        p.start_y_m = number(a[i], v.substr(c + 1));
        p.start_given = true;
      } else {
        throw UsageError("unknown option " + a[i]);
      }
    }
    if (map.empty()) throw UsageError("--map MAP.bt is required");
    if (dir.empty()) throw UsageError("--out DIR is required");
  } catch (const UsageError& e) {
    err << "pm-simulate robvigil: " << e.what() << "\n" << usage();
    return 2;
  }
  try {
    std::filesystem::create_directories(dir);
    const SimSummary s = simulate(map, dir, p);
    out << "wrote " << dir << "/log.rawlog and " << dir << "/truth.tum: " << s.scans << " scans, "
        << s.distance_m << " m driven, " << p.people << " people, " << s.route_area_m2
        << " m2 of free space for the route\n";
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
