// Large maps in small memory (docs/performance.md, "Scaling"): a synthetic campus of
// side x side m at 0.05 m (buildings of 5 m rooms on a grid, open free space between
// them, a fence round it) and a 10,000 x 7,000-cell logistics hall, each built into a 2D
// field, written as a .pmmap, loaded and tracked in. One process per case, because what
// it reports is the process's own memory:
//   campus_bench campus SIDE_M LAYOUT DIR   (LAYOUT = blocks4 or dense16)
//   campus_bench hall LAYOUT DIR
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
#include <string>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"

namespace {

constexpr double kRes = 0.05;

// A building of w x h m at (x0, y0): 5 m rooms, a 1 m door in the middle of each inner
// wall, two doors in the outer wall, a pillar in every room.
void addBuilding(pm::sim::World& world, double x0, double y0, double w, double h) {
  const double room = 5.0, door = 1.0;
  const int nx = static_cast<int>(std::round(w / room)), ny = static_cast<int>(std::round(h / room));
  auto wallX = [&](double x, double ya, double yb, bool with_door) {  // wall along y at x
    const double m = 0.5 * (ya + yb);
    if (!with_door) return world.walls.push_back({{x, ya}, {x, yb}});
    world.walls.push_back({{x, ya}, {x, m - door / 2}});
    world.walls.push_back({{x, m + door / 2}, {x, yb}});
  };
  auto wallY = [&](double y, double xa, double xb, bool with_door) {
    const double m = 0.5 * (xa + xb);
    if (!with_door) return world.walls.push_back({{xa, y}, {xb, y}});
    world.walls.push_back({{xa, y}, {m - door / 2, y}});
    world.walls.push_back({{m + door / 2, y}, {xb, y}});
  };
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const bool outer = i == 0 || i == nx;
      wallX(x0 + i * room, y0 + j * room, y0 + (j + 1) * room, !outer || j == ny / 2);
    }
  }
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const bool outer = j == 0 || j == ny;
      wallY(y0 + j * room, x0 + i * room, x0 + (i + 1) * room, !outer || i == nx / 2);
    }
  }
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x = x0 + i * room + 1.5, y = y0 + j * room + 3.2;
      world.addBox(x, y, x + 0.4, y + 0.4, true);
    }
  }
}

// Buildings of 60 x 40 m on a 100 m pitch (a quarter of the site built), a fence round it.
pm::sim::World campus(double side) {
  pm::sim::World w;
  w.addBox(0.0, 0.0, side, side);
  for (double x = 20.0; x + 60.0 < side; x += 100.0) {
    for (double y = 30.0; y + 40.0 < side; y += 100.0) addBuilding(w, x, y, 60.0, 40.0);
  }
  return w;
}

// 500 x 350 m (10,000 x 7,000 cells at 0.05 m): racks of 40 x 1.2 m in rows 4 m apart.
pm::sim::World hall() {
  pm::sim::World w;
  w.addBox(0.0, 0.0, 499.9, 349.9);
  for (double x = 10.0; x + 40.0 < 490.0; x += 50.0) {
    for (double y = 10.0; y + 1.2 < 340.0; y += 5.2) w.addBox(x, y, x + 40.0, y + 1.2, true);
  }
  return w;
}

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

}  // namespace

int main(int argc, char** argv) {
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
  std::fprintf(stderr,
               "usage: campus_bench campus SIDE_M blocks4|dense16 DIR\n"
               "       campus_bench hall blocks4|dense16 DIR\n");
  return 2;
}
