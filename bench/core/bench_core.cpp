// Kernel benchmarks of the matching core: one Perfect Match at the paper's point counts
// (50 MSL vision points, 361 laser points, 765 tilting-laser points), one cost
// evaluation, one EKF step, one tracking step (predict + match + update), and the field
// build. Figures go to docs/performance.md; scaling with points, map size and hypotheses
// is bench/scaling.
//
// The match benchmarks call the matcher through the DistanceField interface with 3D points
// (z = 0), as pm-localize does; the 3D grid of the tilting laser (METHOD §1) gets its row
// from BM_PerfectMatch3D: the same building extruded into a 3D field, 765 points spread
// in z. BM_FieldLookup*InCache time one lookup with the field in L1, the unit of the lower
// bound in docs/performance.md. PM_FIELD_KERNEL=scalar runs everything on the scalar
// reference path.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pm/field/grid3d.hpp"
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
// The same building extruded into a 0.6 m band of a 3D field (the tilting laser's,
// METHOD §1), 765 points spread over the band's height.
const pm::field::GridField3D& field3D() {
  static const pm::field::GridField3D f = [] {
    const pm::field::OccupancyGrid2D occ = pm::sim::rasterize(scene().world, 0.05, 2.0);
    const auto& g = occ.geometry;
    pm::field::OccupiedVoxels3D o;
    o.geometry = {g.width, g.height, 12, g.resolution, g.origin_x, g.origin_y, 0.3};
    for (int z = 0; z < o.geometry.depth; ++z) {
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          if (occ.isOccupied(x, y)) o.add(x, y, z);
        }
      }
    }
    return pm::field::GridField3D::build(o, {2.0});
  }();
  return f;
}

void BM_PerfectMatch3D(benchmark::State& state) {
  const pm::Pose2D truth{5.0, 4.0, 0.3};
  pm::PointCloud pts = scanWithPoints(765, truth);
  for (Eigen::Index i = 0; i < pts.cols(); ++i) pts(2, i) = 0.35f + 0.5f * (i % 11) / 10.0f;
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  int iterations = 0, evaluations = 0;
  for (auto _ : state) {
    auto r = matcher.match(field3D(), pts, start);
    iterations = r.iterations;
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = static_cast<double>(pts.cols());
  state.counters["rprop_iterations"] = iterations;
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_PerfectMatch3D)->Unit(benchmark::kMicrosecond);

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

// The same for the 3D field: 1024 points in a 1 x 1 x 0.3 m box (2,400 voxels of 4 bytes).
void BM_FieldLookup3DInCache(benchmark::State& state) {
  const auto kernel = state.range(0) ? pm::field::Kernel::kScalar : pm::field::Kernel::kAuto;
  constexpr std::size_t kN = 1024;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> x(kN), y(kN), z(kN), d(kN), gx(kN), gy(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    x[i] = 4.5f + u(rng);
    y[i] = 3.5f + u(rng);
    z[i] = 0.4f + 0.3f * u(rng);
  }
  const pm::field::SampleBatch b{x.data(), y.data(), z.data(), kN, d.data(), gx.data(), gy.data()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(field3D().sampleLocalBatch(b, kernel));
    benchmark::ClobberMemory();
  }
  state.SetLabel(pm::field::toString(pm::field::resolveKernel(kernel)));
  state.counters["ns_per_lookup"] =
      benchmark::Counter(static_cast<double>(kN) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldLookup3DInCache)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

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
