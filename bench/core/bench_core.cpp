// Kernel benchmarks of the matching core: one Perfect Match at the paper's point counts
// (50 MSL vision points, 361 laser points, 765 tilting-laser points), one cost
// evaluation, and the field build. Figures go to docs/performance.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "pm/match/perfect_match.hpp"
#include "pm/match_ceres/ceres_matcher.hpp"
#include "pm/sim/world.hpp"

namespace {

struct Scene {
  pm::sim::World world = pm::sim::roomsWorld();
  pm::field::GridField2D field =
      pm::field::GridField2D::build(pm::sim::rasterize(world, 0.05, 2.0), {2.0});
};
const Scene& scene() {
  static const Scene s;
  return s;
}

pm::PointCloud scanWithPoints(int n, const pm::Pose2D& truth) {
  pm::sim::ScanParams p;
  p.beams = n;
  p.fov_rad = pm::deg2rad(n > 400 ? 240.0 : 180.0);
  p.range_noise_sigma_m = 0.01;
  pm::PointCloud pts = pm::sim::simulateScan(scene().world, truth, p);
  return pts;
}

void BM_PerfectMatch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const pm::Pose2D truth{5.0, 4.0, 0.3};
  const pm::PointCloud pts = scanWithPoints(n, truth);
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  int iterations = 0;
  for (auto _ : state) {
    auto r = matcher.match(scene().field, pts, start);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(pts.cols());
  state.counters["rprop_iterations"] = iterations;
  // Per point and per RPROP iteration, so that scaling with point count is visible.
  state.counters["ns_per_point_iter"] = benchmark::Counter(
      static_cast<double>(pts.cols()) * std::max(iterations, 1) *
          static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PerfectMatch)->Arg(50)->Arg(361)->Arg(765)->Unit(benchmark::kMicrosecond);

void BM_CostAndGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const pm::PointCloud pts = scanWithPoints(n, {5.0, 4.0, 0.3});
  pm::match::PerfectMatcher matcher;
  for (auto _ : state) {
    auto c = matcher.evaluate(scene().field, pts, {5.05, 3.95, 0.32});
    benchmark::DoNotOptimize(c);
  }
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(pts.cols()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CostAndGradient)->Arg(50)->Arg(361)->Arg(765)->Unit(benchmark::kNanosecond);

void BM_CeresMatch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const pm::Pose2D truth{5.0, 4.0, 0.3};
  const pm::PointCloud pts = scanWithPoints(n, truth);
  const pm::match_ceres::CeresMatcher ceres(scene().field);
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  for (auto _ : state) {
    auto r = ceres.match(pts, start);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_CeresMatch)->Arg(361)->Unit(benchmark::kMicrosecond);

void BM_FieldBuild(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  pm::field::GridGeometry2D g{side, side, 0.05, 0.0, 0.0};
  pm::field::OccupancyGrid2D occ(g, pm::field::kFree);
  std::mt19937 rng(5);
  std::bernoulli_distribution wall(0.02);
  for (auto& c : occ.state) c = wall(rng) ? pm::field::kOccupied : pm::field::kFree;
  for (auto _ : state) {
    auto f = pm::field::GridField2D::build(occ, {2.0});
    benchmark::DoNotOptimize(f);
  }
  state.counters["ns_per_cell"] = benchmark::Counter(
      static_cast<double>(g.cells()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldBuild)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
