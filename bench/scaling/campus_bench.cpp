// Large maps in small memory (docs/performance.md, "Scaling"): a synthetic campus of
// side x side m at 0.05 m (buildings of 5 m rooms on a grid, open free space between
// them, a fence round it) and a 10,000 x 7,000-cell logistics hall, each built into a 2D
// field, written as a .pmmap, loaded and tracked in. One process per case, because what
// it reports is the process's own memory:
//   campus_bench campus SIDE_M LAYOUT DIR   (LAYOUT = blocks4 or dense16)
//   campus_bench hall LAYOUT DIR
//   campus_bench global campus|building SIDE_M LAYOUT MAX_HYP [MAX_LOG_S [PMMAP]]
// The last: global localisation without a compass (METHOD §4, 12 headings per grid
// position, one thread) of a robot driving straight at 0.5 m/s from a corner of the site
// or of the building (exact odometry, a 270-degree scan at 10 Hz),
// first_cycle_max_hypotheses = MAX_HYP (0 = lay them all): the first cycle's CPU and wall
// time, the hypotheses laid, whether one near the truth survived it, and the decision
// (pose error, log time, CPU) within MAX_LOG_S (20) s of log. With PMMAP (the file the
// campus case wrote for the same SIDE_M) the map is read as pm-localize reads it, so the
// resident set is the one a robot localising globally in that site has.
// Prints one "key: value" per line: cells, blocks stored, field and file size, build and
// load time (wall and CPU), peak resident set during the build (VmHWM after a reset) and
// resident set after loading and while matching (VmRSS), time per match (361 points,
// started 0.1 m / 3 deg off, as a tracking step's match).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <exception>
#include <string>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/sim/world.hpp"
#include "worlds.hpp"

namespace {

using pm::bench::buildingWorld;
using pm::bench::campus;
using pm::bench::hall;

constexpr double kRes = 0.05;

double procKb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string k;
  while (f >> k) {
    if (k == key) {
      double kb = 0;
      f >> kb;
      return kb;
    }
    std::getline(f, k);
  }
  return -1;
}
double rssMb() { return procKb("VmRSS:") / 1024.0; }
double peakMb() { return procKb("VmHWM:") / 1024.0; }
void resetPeak() { std::ofstream("/proc/self/clear_refs") << "5"; }

double cpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
struct Timer {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpuS();
  double wallS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  }
  double cpuElapsed() const { return cpuS() - cpu; }
};

// The walls within `radius` of p: the scan simulator tests every wall, and the robot
// sees only those near it.
pm::sim::World near(const pm::sim::World& w, const Eigen::Vector2d& p, double radius) {
  pm::sim::World out;
  for (const auto& s : w.walls) {
    if ((s.a - p).norm() < radius || (s.b - p).norm() < radius) out.walls.push_back(s);
  }
  return out;
}

// Matches along a line of poses inside the map; returns the mean time per match (s).
double matchTime(const pm::sim::World& world, const pm::field::GridField2D& field,
                 Eigen::Vector2d from, Eigen::Vector2d to, int steps) {
  pm::match::PerfectMatcher matcher;
  double total = 0.0;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector2d p = from + (to - from) * (double(k) / steps);
    const pm::Pose2D truth{p.x(), p.y(), 0.3 + 0.01 * k};
    pm::sim::ScanParams sp;
    sp.beams = 361;
    sp.fov_rad = pm::deg2rad(270.0);
    sp.range_noise_sigma_m = 0.01;
    const pm::PointCloud pts = pm::sim::simulateScan(near(world, p, 35.0), truth, sp);
    const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
    const Timer t;
    const auto r = matcher.match(field, pts, start);
    total += t.cpuElapsed();
    if (std::hypot(r.pose.x - truth.x, r.pose.y - truth.y) > 0.05) {
      std::printf("warning: match %d ended %.3f m from the truth\n", k,
                  std::hypot(r.pose.x - truth.x, r.pose.y - truth.y));
    }
  }
  return total / steps;
}

int run(const pm::sim::World& world, pm::field::FieldLayout layout, const std::string& path,
        Eigen::Vector2d from, Eigen::Vector2d to) {
  std::printf("rss_at_start_MB: %.1f\n", rssMb());
  {
    Timer t;
    pm::mapfile::MapData m;
    m.occupancy = pm::sim::rasterize(world, kRes, 2.0);
    const auto& g = m.occupancy.geometry;
    std::printf("grid: %d x %d cells (%.1f M), rasterised in %.2f s\n", g.width, g.height,
                double(g.cells()) / 1e6, t.wallS());
    resetPeak();
    const Timer b;
    m.field = pm::field::GridField2D::build(m.occupancy, {2.0, layout});
    std::printf("build_wall_s: %.2f\nbuild_cpu_s: %.2f\n", b.wallS(), b.cpuElapsed());
    std::printf("build_peak_MB: %.1f\n", peakMb());
    if (layout == pm::field::FieldLayout::kBlocks4) {
      const auto& bl = m.field.blocks();
      std::printf("blocks: %zu stored of %zu positions (%.1f %%)\n", bl.blockCount(),
                  bl.index.size(), 100.0 * double(bl.blockCount()) / double(bl.index.size()));
    }
    std::printf("field_MB: %.1f\noccupancy_MB: %.1f\n", double(m.field.memoryBytes()) / (1 << 20),
                double(g.cells()) / (1 << 20));
    m.meta.source = "campus_bench";
    const Timer w;
    pm::mapfile::writePmMap(path, m);
    std::printf("write_wall_s: %.2f\nfile_MB: %.1f\n", w.wallS(),
                double(std::filesystem::file_size(path)) / (1 << 20));
  }
  std::printf("rss_after_build_freed_MB: %.1f\n", rssMb());
  {
    const Timer l;
    const pm::mapfile::MapData eager = pm::mapfile::readPmMap(path);
    std::printf("load_wall_s: %.3f\nload_cpu_s: %.3f\n", l.wallS(), l.cpuElapsed());
  }
  resetPeak();
  pm::mapfile::ReadOptions deferred;
  deferred.check_blocks = false;
  const Timer l;
  const pm::mapfile::MapData m = pm::mapfile::readPmMap(path, deferred);
  std::printf("load_deferred_wall_s: %.3f\nload_deferred_cpu_s: %.3f\n", l.wallS(), l.cpuElapsed());
  std::printf("rss_after_load_MB: %.1f\n", rssMb());
  if (m.deferred_block_check) {
    const Timer c;
    m.deferred_block_check();
    std::printf("deferred_block_check_wall_s: %.3f\nrss_after_check_MB: %.1f\n", c.wallS(), rssMb());
  }
  const double per_match = matchTime(world, m.field, from, to, 50);
  std::printf("match_us: %.1f\n", per_match * 1e6);
  std::printf("rss_while_matching_MB: %.1f\npeak_since_load_MB: %.1f\n", rssMb(), peakMb());
  return 0;
}


// The live hypothesis nearest the truth (position, among those within 20 deg of its
// heading): whether the first cycle kept one the robot can converge from.
double nearestHypothesis(const pm::global::GlobalLocalizer& g, const pm::Pose2D& truth) {
  double best = INFINITY;
  for (const pm::global::Hypothesis& h : g.hypotheses()) {
    if (std::abs(pm::wrapAngle(h.pose.theta - truth.theta)) > pm::deg2rad(20.0)) continue;
    best = std::min(best, std::hypot(h.pose.x - truth.x, h.pose.y - truth.y));
  }
  return best;
}

void printDecision(const pm::global::GlobalLocalizer& g, const pm::Pose2D& truth, double t,
                   double cpu) {
  if (!g.decided()) {
    std::printf("decision: none within %.1f s of log (%zu live), cpu_s: %.2f\n", t,
                g.hypotheses().size(), cpu);
    for (std::size_t i = 0; i < std::min<std::size_t>(5, g.hypotheses().size()); ++i) {
      const pm::global::Hypothesis& h = g.hypotheses()[i];
      std::printf("live: %.2f %.2f %.1f deg, windowed cost %.3f, inliers %.2f\n", h.pose.x,
                  h.pose.y, pm::rad2deg(h.pose.theta), h.window_cost, h.inlier_fraction);
    }
    std::printf("truth: %.2f %.2f %.1f deg\n", truth.x, truth.y, pm::rad2deg(truth.theta));
    return;
  }
  const pm::Pose2D& d = g.decision()->pose;
  const double err = std::hypot(d.x - truth.x, d.y - truth.y);
  const double derr = pm::rad2deg(std::abs(pm::wrapAngle(d.theta - truth.theta)));
  std::printf("decision: %s, %.3f m %.2f deg off, log_s: %.1f, cpu_s: %.2f\n",
              err < 0.3 && derr < 10.0 ? "correct" : "wrong", err, derr, t, cpu);
}

// The map as pm-localize has it: read from `pmmap` (mapped, as readPmMap does), or built
// here from the world when no file is given.
pm::mapfile::MapData globalMap(const pm::sim::World& world, pm::field::FieldLayout layout,
                               const std::string& pmmap) {
  if (!pmmap.empty()) {
    const Timer l;
    pm::mapfile::MapData m = pm::mapfile::readPmMap(pmmap);
    // The file must be this world's map (the campus case's for the same SIDE_M): the
    // walls' box plus the 2 m margin rasterize gives it, within a cell.
    Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
    for (const auto& w : world.walls) {
      lo = lo.cwiseMin(w.a).cwiseMin(w.b);
      hi = hi.cwiseMax(w.a).cwiseMax(w.b);
    }
    const auto& g = m.occupancy.geometry;
    const Eigen::Vector2d extent = hi - lo + Eigen::Vector2d(4.0, 4.0);
    if (m.meta.source != "campus_bench" ||
        std::abs(g.width * g.resolution - extent.x()) > 2 * kRes ||
        std::abs(g.height * g.resolution - extent.y()) > 2 * kRes) {
      throw std::runtime_error(pmmap + ": not the map campus_bench campus writes for this " +
                               "side (" + std::to_string(g.width) + " x " +
                               std::to_string(g.height) + " cells, source \"" +
                               m.meta.source + "\")");
    }
    std::printf("load_cpu_s: %.3f\nrss_after_load_MB: %.1f\npeak_after_load_MB: %.1f\n",
                l.cpuElapsed(), rssMb(), peakMb());
    return m;
  }
  pm::mapfile::MapData m;
  m.occupancy = pm::sim::rasterize(world, kRes, 2.0);
  m.field = pm::field::GridField2D::build(m.occupancy, {2.0, layout});
  return m;
}

int runGlobal(const pm::sim::World& world, pm::field::FieldLayout layout, const pm::Pose2D& from,
              int max_hypotheses, double max_log_s, const std::string& pmmap) {
  const pm::mapfile::MapData map = globalMap(world, layout, pmmap);
  const pm::field::OccupancyGrid2D& occ = map.occupancy;
  const pm::field::GridField2D& field = map.field;
  pm::sim::ScanParams sp;
  sp.beams = 361;
  sp.fov_rad = pm::deg2rad(270.0);
  sp.range_noise_sigma_m = 0.01;
  pm::global::GlobalParams p;
  p.first_cycle_max_hypotheses = max_hypotheses;
  p.threads = 1;
  pm::global::GlobalLocalizer g(field, p);
  const Timer start;
  g.start(occ, {}, /*use_compass=*/false);
  std::printf("grid_positions: %zu\nstart_cpu_s: %.2f\n", g.gridSize(), start.cpuElapsed());
  std::printf("rss_after_start_MB: %.1f (anonymous %.1f, file %.1f)\npeak_after_start_MB: %.1f\n",
              rssMb(), procKb("RssAnon:") / 1024.0, procKb("RssFile:") / 1024.0, peakMb());
  const Timer all;
  pm::Pose2D truth = from;
  const int cycles = static_cast<int>(std::lround(max_log_s * 10.0));
  for (int c = 0; c <= cycles && !g.decided(); ++c) {
    const double t = 0.1 * c, v = 0.5;
    truth = {from.x + v * t * std::cos(from.theta), from.y + v * t * std::sin(from.theta),
             from.theta};
    sp.seed = static_cast<std::uint32_t>(c + 1);  // a new noise draw every scan
    const pm::PointCloud pts =
        pm::sim::simulateScan(near(world, {truth.x, truth.y}, 35.0), truth, sp);
    g.addOdometry(t, truth);
    const Timer cycle;
    const pm::global::GlobalCycle r = g.addScan(t, pts);
    if (c == 0) {
      std::printf("first_cycle_cpu_s: %.3f\nfirst_cycle_wall_s: %.3f\n", cycle.cpuElapsed(),
                  cycle.wallS());
      std::printf("laid: %zu\nlive_after_first: %zu\nnearest_to_truth_m: %.2f\n",
                  r.hypotheses.size(), r.live, nearestHypothesis(g, truth));
      std::printf("note: %s\nrss_after_first_cycle_MB: %.1f (anonymous %.1f, file %.1f)\n",
                  r.note.c_str(), rssMb(), procKb("RssAnon:") / 1024.0,
                  procKb("RssFile:") / 1024.0);
    }
    if (g.decided() || c == cycles) printDecision(g, truth, t, all.cpuElapsed());
  }
  std::printf("peak_MB: %.1f\n", peakMb());
  return 0;
}


int runCase(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  pm::field::FieldLayout layout = pm::field::FieldLayout::kBlocks4;
  if (what == "campus" && argc == 5 && pm::field::parseFieldLayout(argv[3], &layout)) {
    const double side = std::atof(argv[2]);
    if (!(side >= 100.0 && side <= 2000.0)) {
      std::fprintf(stderr, "campus_bench: SIDE_M must be in [100, 2000], got %s\n", argv[2]);
      return 2;
    }
    // Along the corridor-like row of rooms of the first building.
    return run(campus(side), layout, std::string(argv[4]) + "/campus.pmmap", {22.5, 32.5},
               {77.5, 32.5});
  }
  if (what == "hall" && argc == 4 && pm::field::parseFieldLayout(argv[2], &layout)) {
    return run(hall(), layout, std::string(argv[3]) + "/hall.pmmap", {12.0, 13.2}, {48.0, 13.2});
  }
  if (what == "global" && argc >= 6 && argc <= 8 &&
      pm::field::parseFieldLayout(argv[4], &layout)) {
    const std::string map = argv[2];
    const double side = std::atof(argv[3]);
    const int max_hyp = std::atoi(argv[5]);
    const double max_log_s = argc >= 7 ? std::atof(argv[6]) : 20.0;
    const std::string pmmap = argc == 8 ? argv[7] : "";
    if ((map != "campus" && map != "building") || !(side >= 100.0 && side <= 2000.0) ||
        max_hyp < 0 || !(max_log_s >= 0.0 && max_log_s <= 600.0) ||
        (!pmmap.empty() && map != "campus")) {
      std::fprintf(stderr, "campus_bench global: campus|building, SIDE_M in [100, 2000], "
                           "MAX_HYP >= 0, MAX_LOG_S in [0, 600], PMMAP with campus only\n");
      return 2;
    }
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each figure as it is measured
    // From near the site's corner towards the first building: both fences, the building's
    // corner and the door in its west wall in view (the campus is symmetric under a half
    // turn about its centre, the door's place in the wall is not; 14 degrees off the
    // nearest laid heading), or from the building's corner room through the doors of the
    // first row of rooms.
    return map == "campus"
               ? runGlobal(campus(side), layout, {10.0, 28.0, 0.25}, max_hyp, max_log_s, pmmap)
               : runGlobal(buildingWorld(side), layout, {1.0, 2.5, 0.0}, max_hyp, max_log_s, pmmap);
  }
  std::fprintf(stderr,
               "usage: campus_bench campus SIDE_M blocks4|dense16 DIR\n"
               "       campus_bench global campus|building SIDE_M blocks4|dense16 MAX_HYP "
               "[MAX_LOG_S [PMMAP]]\n"
               "       campus_bench hall blocks4|dense16 DIR\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return runCase(argc, argv);
  } catch (const std::exception& e) {  // a file that is missing, damaged or another map's
    std::fprintf(stderr, "campus_bench: %s\n", e.what());
    return 1;
  }
}
