#pragma once
// A synthetic run for the pm-localize tests: the simulator's rooms world as a .pmmap, a
// robot driving through a door and turning, its true poses as a TUM file and the run as
// a CARMEN log (FLASER lines with drifting odometry). The simulator shares no code with
// the localiser, so the true poses are ground truth.

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pm/io/tum.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/sim/world.hpp"
#include "pm_test_util.hpp"

namespace pm::localize_test {

struct Scenario {
  sim::World world = sim::roomsWorld();
  std::vector<Pose2D> truth;     // one per scan
  std::vector<Pose2D> odometry;  // cumulative, drifting
  std::vector<std::vector<double>> ranges;  // 180 beams, -90 .. 89 deg (CARMEN's rule)
  std::vector<double> t_logger, t_ipc;
};

// Drives east from (1.5, 4) through the door in the wall at x = 4, then turns right in
// place. Odometry over-reads distance by 3 % and turns 1 deg/m too far (seeded noise).
inline Scenario makeScenario(int steps_straight = 50, int steps_turn = 10) {
  Scenario s;
  Pose2D p{1.5, 4.0, 0.0};
  for (int k = 0; k < steps_straight + steps_turn; ++k) {
    if (k > 0) {
      if (k < steps_straight) {
        p.x += 0.1;
        p.theta = 0.05 * std::sin(0.2 * k);
      } else {
        p.theta = wrapAngle(p.theta - deg2rad(9.0));
      }
    }
    s.truth.push_back(p);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  Pose2D odo{0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    if (k > 0) {
      const Pose2D inc = between(s.truth[k - 1], s.truth[k]);
      const double d = std::hypot(inc.x, inc.y);
      Pose2D biased{inc.x * 1.03 + noise(rng), inc.y * 1.03 + noise(rng),
                    inc.theta + deg2rad(1.0) * d + noise(rng)};
      odo = compose(odo, biased);
    }
    s.odometry.push_back(odo);
    sim::ScanParams sp;
    sp.beams = 181;
    sp.range_max_m = 30.0;
    sp.range_noise_sigma_m = 0.005;
    sp.seed = static_cast<std::uint32_t>(100 + k);
    std::vector<double> r = sim::simulateRanges(s.world, s.truth[k], sp);
    r.pop_back();  // 180 beams: -90 .. 89 deg
    s.ranges.push_back(r);
    s.t_logger.push_back(100.0 + 0.2 * static_cast<double>(k));
    s.t_ipc.push_back(5000.0 + 0.2 * static_cast<double>(k));
  }
  return s;
}

// One FLASER line of scan k; `ranges` overrides the simulated ranges when given.
inline std::string flaserLine(const Scenario& s, std::size_t k,
                              const std::vector<std::string>* ranges = nullptr) {
  std::ostringstream l;
  l.precision(9);
  l << "FLASER " << s.ranges[k].size();
  for (std::size_t i = 0; i < s.ranges[k].size(); ++i) {
    if (ranges) {
      l << " " << (*ranges)[i];
    } else {
      const double r = s.ranges[k][i];
      l << " " << (std::isfinite(r) ? r : 81.9);  // beyond the SICK's 81 m: no echo
    }
  }
  const Pose2D& o = s.odometry[k];
  l << " " << o.x << " " << o.y << " " << o.theta << " " << o.x << " " << o.y << " " << o.theta
    << " " << s.t_ipc[k] << " sim " << s.t_logger[k] << "\n";
  return l.str();
}

inline std::string carmenLog(const Scenario& s) {
  std::string text = "# synthetic CARMEN log (pm-localize tests)\n";
  for (std::size_t k = 0; k < s.truth.size(); ++k) text += flaserLine(s, k);
  return text;
}

// True poses at the scans' ipc times (what pm-localize's TUM output uses for CARMEN).
inline std::string truthTum(const Scenario& s) {
  std::vector<io::TumPose> poses;
  for (std::size_t k = 0; k < s.truth.size(); ++k) poses.push_back({s.t_ipc[k], s.truth[k]});
  return io::formatTum(poses);
}

inline void writeMap(const Scenario& s, const std::string& path, double d_max_m = 2.0) {
  mapfile::MapData m;
  m.occupancy = sim::rasterize(s.world, 0.05, 1.0);
  field::FieldParams fp;
  fp.d_max_m = d_max_m;
  m.field = field::GridField2D::build(m.occupancy, fp);
  m.meta.source = "pm::sim rooms world";
  mapfile::writePmMap(path, m);
}

}  // namespace pm::localize_test
