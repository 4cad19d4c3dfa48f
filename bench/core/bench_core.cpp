// Kernel benchmarks of the matching core: one Perfect Match at the paper's point counts
// (50 MSL vision points, 361 laser points, 765 tilting-laser points), one cost
// evaluation, one EKF step, one tracking step (predict + match + update), and the field
// build. Figures go to docs/performance.md; scaling with points, map size and hypotheses
// is bench/scaling.
//
// The match benchmarks call the matcher through the DistanceField interface with 3D points
// (z = 0), as pm-localize does; the 3D grid of the tilting laser (METHOD §1) gets its row
// from a copy of BM_PerfectMatch with that field and a 765-point cloud spread in z.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pm/track/tracker.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/match_ceres/ceres_matcher.hpp"
#include "pm/sim/world.hpp"
#include "pm/track/ekf.hpp"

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
  int iterations = 0, evaluations = 0;
  for (auto _ : state) {
    auto r = matcher.match(scene().field, pts, start);
    iterations = r.iterations;
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = evaluations;
  state.counters["points"] = static_cast<double>(pts.cols());
  state.counters["field_dims"] = scene().field.dimensions();
  state.counters["rprop_iterations"] = iterations;
  // Per point (whole match), and per point and RPROP iteration, so that scaling with point
  // count is visible.
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(pts.cols()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_point_iter"] =
      benchmark::Counter(static_cast<double>(pts.cols()) * std::max(iterations, 1) *
                             static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PerfectMatch)->Arg(50)->Arg(180)->Arg(361)->Arg(765)->Unit(benchmark::kMicrosecond);

void BM_CostAndGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const pm::PointCloud pts = scanWithPoints(n, {5.0, 4.0, 0.3});
  pm::match::PerfectMatcher matcher;
  for (auto _ : state) {
    auto c = matcher.evaluate(scene().field, pts, {5.05, 3.95, 0.32});
    benchmark::DoNotOptimize(c);
  }
  state.counters["ns_per_point"] =
      benchmark::Counter(static_cast<double>(pts.cols()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CostAndGradient)->Arg(50)->Arg(180)->Arg(361)->Arg(765)->Unit(benchmark::kNanosecond);

// The lower bound's unit (docs/performance.md "Per step"): one field lookup with the
// field in L1 cache. 1024 points in a 1 x 1 m patch (400 cells of 16 bytes), sampled as
// the matcher does (structure-of-arrays batch, the kernel chosen at run time; arg 1 forces
// the scalar reference). A match can not be faster than evaluations x points x this.
void BM_FieldLookupInCache(benchmark::State& state) {
  const auto kernel = state.range(0) ? pm::field::Kernel::kScalar : pm::field::Kernel::kAuto;
  constexpr std::size_t kN = 1024;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Eigen::Vector2d o = scene().field.localOrigin();
  std::vector<float> x(kN), y(kN), z(kN, 0.0f), d(kN), gx(kN), gy(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    x[i] = static_cast<float>(4.5 - o.x()) + u(rng);
    y[i] = static_cast<float>(3.5 - o.y()) + u(rng);
  }
  const pm::field::SampleBatch b{x.data(), y.data(), z.data(), kN, d.data(), gx.data(), gy.data()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(scene().field.sampleLocalBatch(b, kernel));
    benchmark::ClobberMemory();
  }
  state.SetLabel(pm::field::toString(pm::field::resolveKernel(kernel)));
  state.counters["ns_per_lookup"] =
      benchmark::Counter(static_cast<double>(kN) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldLookupInCache)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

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

// One EKF step alone (METHOD §3): odometry prediction and the update with a match's
// pose and covariance; no matching.
void BM_EkfStep(benchmark::State& state) {
  pm::track::EkfState s;
  s.pose = {5.0, 4.0, 0.3};
  const pm::track::OdometryModelParams odo;
  const pm::track::OdometryIncrement inc{0.05, pm::deg2rad(1.0)};
  const Eigen::Matrix3d r = Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal();
  for (auto _ : state) {
    pm::track::predict(s, inc, odo);
    pm::track::update(s, {s.pose.x + 0.01, s.pose.y - 0.01, s.pose.theta + 0.002}, r);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_EkfStep)->Unit(benchmark::kNanosecond);

// One Position Tracking step as pm-localize runs it (Tracker::addScan: prediction, Perfect
// Match from the predicted pose, checks, update), along a 0.5 m circle with odometry that
// over-reads distance by 5 % and turn by 3 %, so every match has a correction to make.
void BM_TrackerStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  constexpr int kPoses = 64;
  std::vector<pm::Pose2D> truth, odom;
  std::vector<pm::PointCloud> scans;
  pm::Pose2D o{0.0, 0.0, 0.0};
  for (int k = 0; k < kPoses; ++k) {
    const double a = 2.0 * pm::kPi * k / kPoses;
    truth.push_back({5.0 + 0.5 * std::cos(a), 4.0 + 0.5 * std::sin(a), a + pm::kPi / 2});
    scans.push_back(scanWithPoints(n, truth.back()));
    if (k > 0) {
      const pm::Pose2D d = pm::between(truth[k - 1], truth[k]);
      o = pm::compose(o, {1.05 * d.x, 1.05 * d.y, 1.03 * d.theta});
    }
    odom.push_back(o);
  }
  pm::track::Tracker tracker(scene().field, pm::track::TrackerParams{});
  tracker.reset(truth[0]);
  std::size_t k = 0, tracking = 0, steps = 0;
  double t = 0.0;
  for (auto _ : state) {
    if (++k == kPoses) {  // back to the start: the odometry jumps, so start afresh
      state.PauseTiming();
      k = 0;
      tracker.reset(truth[0]);
      state.ResumeTiming();
    }
    t += 0.1;
    tracker.addOdometry(t, odom[k]);
    const pm::track::StepResult r = tracker.addScan(t, scans[k]);
    tracking += r.step_state == pm::track::StepState::kTracking;
    ++steps;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(scans[0].cols());
  state.counters["tracking_fraction"] = steps ? static_cast<double>(tracking) / steps : 0.0;
  state.counters["ns_per_point"] = benchmark::Counter(
      static_cast<double>(scans[0].cols()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TrackerStep)->Arg(180)->Arg(361)->Unit(benchmark::kMicrosecond);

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
  state.counters["ns_per_cell"] =
      benchmark::Counter(static_cast<double>(g.cells()) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldBuild)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
