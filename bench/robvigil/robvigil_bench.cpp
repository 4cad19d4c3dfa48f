// RobVigil kernels (docs/performance.md): one Perfect Match of 765 tilting-laser points
// (the paper's count per 100 ms cycle) against the 3D field of geb079.bt above 1.8 m,
// beside the 2D match of the same 765 points against the planar slice of that field at
// 2 m (same x/y grid, bilinear instead of trilinear); and one batch lookup of each.
// The points are surface voxels of the band seen from a pose in the corridor, in range
// of the Hokuyo (5.6 m); the match starts 10 cm / 3 deg off.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <random>

#include "pm/mapbuild/tool.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace {

const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";

struct Scene {
  pm::mapfile::MapData map;
  pm::field::GridField2D slice;
  pm::Pose2D truth{22.0, 0.2, 0.1};
  pm::PointCloud points;  // vehicle frame
  pm::PointCloud world;   // the same at the true pose
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const std::string out = (std::filesystem::temp_directory_path() / "pm_bench_geb079.pmmap").string();
    const char* argv[] = {"pm-map-build", kGeb079.c_str(), "--out", out.c_str(), "--quiet"};
    if (pm::mapbuild::runMapBuildTool(5, argv) != 0) std::abort();
    sc.map = pm::mapfile::readPmMap(out);
    sc.slice = sc.map.field3d.sliceAt(2.0);
    const pm::field::GridGeometry3D& g = sc.map.field3d.geometry();
    std::vector<Eigen::Vector3f> surface;
    for (int z = 0; z < g.depth; ++z)
      for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
          const double dx = g.cellCenterX(x) - sc.truth.x, dy = g.cellCenterY(y) - sc.truth.y;
          if (sc.map.field3d.cell(x, y, z).d == 0 && std::hypot(dx, dy) < 5.0) {
            surface.push_back({float(g.cellCenterX(x)), float(g.cellCenterY(y)), float(g.cellCenterZ(z))});
          }
        }
    std::mt19937 rng(1);
    std::shuffle(surface.begin(), surface.end(), rng);
    sc.points.resize(3, 765);
    sc.world.resize(3, 765);
    const double c = std::cos(sc.truth.theta), sn = std::sin(sc.truth.theta);
    for (int i = 0; i < 765; ++i) {
      const Eigen::Vector3f& w = surface[i % surface.size()];
      const double dx = w.x() - sc.truth.x, dy = w.y() - sc.truth.y;
      sc.points.col(i) << float(c * dx + sn * dy), float(-sn * dx + c * dy), w.z();
      sc.world.col(i) = w;
    }
    return sc;
  }();
  return s;
}

void matchOn(benchmark::State& state, const pm::field::DistanceField& field) {
  const Scene& sc = scene();
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{sc.truth.x + 0.1, sc.truth.y - 0.05, sc.truth.theta + 3.0 * M_PI / 180};
  pm::match::MatchResult r;
  for (auto _ : state) {
    r = matcher.match(field, sc.points, start);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = double(sc.points.cols());
  state.counters["rprop_iterations"] = r.iterations;
  state.counters["error_m"] = std::hypot(r.pose.x - sc.truth.x, r.pose.y - sc.truth.y);
}

void BM_PerfectMatch765_3D(benchmark::State& state) { matchOn(state, scene().map.field3d); }
void BM_PerfectMatch765_2D(benchmark::State& state) { matchOn(state, scene().slice); }

void lookupOn(benchmark::State& state, const pm::field::DistanceField& field) {
  const Scene& sc = scene();
  std::vector<pm::field::Sample> out(sc.points.cols());
  for (auto _ : state) {
    field.sample(sc.world, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * sc.points.cols());
}
void BM_Lookup765_3D(benchmark::State& state) { lookupOn(state, scene().map.field3d); }
void BM_Lookup765_2D(benchmark::State& state) { lookupOn(state, scene().slice); }

// Loading the geb079 .pmmap (4.8 MB): header peek, one read, CRC-32, checks.
void BM_LoadGeb079(benchmark::State& state) {
  scene();
  const std::string path = (std::filesystem::temp_directory_path() / "pm_bench_geb079.pmmap").string();
  for (auto _ : state) {
    pm::mapfile::MapData m = pm::mapfile::readPmMap(path);
    benchmark::DoNotOptimize(m.field3d.cells().data());
  }
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(path));
}

BENCHMARK(BM_LoadGeb079)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerfectMatch765_3D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PerfectMatch765_2D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lookup765_3D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lookup765_2D)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
