// How time and memory grow (docs/performance.md, "Scaling"):
//   - with points per scan: one Perfect Match of 50 ... 3000 points;
//   - with map size: distance-field build, .pmmap load and one match on square buildings
//     of 10 ... 200 m at 0.05 m (200 x 200 m = 16 million cells);
//   - for global localisation (METHOD §4): one cycle of the hypotheses, with their number
//     set by the grid spacing on a fixed map and by the map area at the default spacing.
// Memory is given as bytes of the data structures, plus the peak resident set during the
// field build (Linux: VmHWM after resetting it through /proc/self/clear_refs).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pm/field/grid2d.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/sim/world.hpp"
#include "worlds.hpp"

namespace {

using pm::bench::buildingWorld;

constexpr double kRes = 0.05;
constexpr double kMargin = 2.0;

struct Building {
  pm::sim::World world;
  pm::field::OccupancyGrid2D occupancy;
  std::unique_ptr<pm::field::GridField2D> field;  // built on first use
};

Building& building(double side_m) {
  static std::map<int, std::unique_ptr<Building>> cache;
  auto& b = cache[static_cast<int>(side_m)];
  if (!b) {
    b = std::make_unique<Building>();
    b->world = buildingWorld(side_m);
    b->occupancy = pm::sim::rasterize(b->world, kRes, kMargin);
  }
  return *b;
}

const pm::field::GridField2D& buildingField(double side_m) {
  Building& b = building(side_m);
  if (!b.field) {
    b.field =
        std::make_unique<pm::field::GridField2D>(pm::field::GridField2D::build(b.occupancy, {2.0}));
  }
  return *b.field;
}

// Peak resident set size since the last reset, in MB; negative when unavailable.
bool resetPeakRss() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return static_cast<bool>(f);
}
double peakRssMb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      f >> kb;
      return kb / 1024.0;
    }
    std::getline(f, key);
  }
  return -1.0;
}

pm::PointCloud scan(const pm::sim::World& w, const pm::Pose2D& pose, int beams, double fov_deg) {
  pm::sim::ScanParams p;
  p.beams = beams;
  p.fov_rad = pm::deg2rad(fov_deg);
  p.range_noise_sigma_m = 0.01;
  return pm::sim::simulateScan(w, pose, p);
}

// --- the field's layout -------------------------------------------------------------------

// One batch lookup of a 361-point scan and one match, on the 50 m building's field in each
// layout (arg 0: 0 = dense16, 1 = blocks4) and kernel (arg 1: 0 = auto, 1 = scalar).
const pm::field::GridField2D& layoutField(int layout) {
  static const pm::field::GridField2D dense =
      buildingField(50.0).withLayout(pm::field::FieldLayout::kDense16);
  static const pm::field::GridField2D blocks = dense.withLayout(pm::field::FieldLayout::kBlocks4);
  return layout ? blocks : dense;
}

void BM_FieldLookupLayout(benchmark::State& state) {
  const pm::field::GridField2D& f = layoutField(static_cast<int>(state.range(0)));
  const auto kernel = state.range(1) ? pm::field::Kernel::kScalar : pm::field::Kernel::kAuto;
  const pm::PointCloud pts = scan(building(50.0).world, {12.3, 17.1, 0.4}, 361, 270.0);
  const std::size_t n = static_cast<std::size_t>(pts.cols());
  const Eigen::Vector2d o = f.localOrigin();
  std::vector<float> x(n), y(n), d(n), gx(n), gy(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<float>(pts(0, Eigen::Index(i)) - o.x());
    y[i] = static_cast<float>(pts(1, Eigen::Index(i)) - o.y());
  }
  const pm::field::SampleBatch b{x.data(), y.data(), nullptr, n, d.data(), gx.data(), gy.data()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.sampleLocalBatch(b, kernel));
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(pm::field::toString(f.layout())) + " " +
                 pm::field::toString(pm::field::resolveKernel(kernel)));
  state.counters["field_MB"] = static_cast<double>(f.memoryBytes()) / (1 << 20);
  state.counters["ns_per_lookup"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldLookupLayout)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1});

void BM_MatchLayout(benchmark::State& state) {
  const pm::field::GridField2D& f = layoutField(static_cast<int>(state.range(0)));
  const pm::Pose2D truth{12.3, 17.1, 0.4};
  const pm::PointCloud pts = scan(building(50.0).world, truth, 361, 270.0);
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  int iterations = 0;
  for (auto _ : state) {
    auto r = matcher.match(f, pts, start);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(pm::field::toString(f.layout()));
  state.counters["rprop_iterations"] = iterations;
}
BENCHMARK(BM_MatchLayout)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// --- points per scan --------------------------------------------------------------------

void BM_MatchPoints(benchmark::State& state) {
  static const pm::sim::World world = pm::sim::roomsWorld();
  static const pm::field::GridField2D field =
      pm::field::GridField2D::build(pm::sim::rasterize(world, kRes, 2.0), {2.0});
  const int n = static_cast<int>(state.range(0));
  const pm::Pose2D truth{5.0, 4.0, 0.3};
  const pm::PointCloud pts = scan(world, truth, n, 270.0);
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  int iterations = 0;
  for (auto _ : state) {
    auto r = matcher.match(field, pts, start);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  const double points = static_cast<double>(pts.cols());
  state.counters["points"] = points;
  state.counters["rprop_iterations"] = iterations;
  state.counters["ns_per_point"] =
      benchmark::Counter(points * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MatchPoints)
    ->Arg(50)
    ->Arg(90)
    ->Arg(180)
    ->Arg(361)
    ->Arg(765)
    ->Arg(1500)
    ->Arg(3000)
    ->Unit(benchmark::kMicrosecond);

// --- map size ---------------------------------------------------------------------------

void mapCounters(benchmark::State& state, const pm::field::OccupancyGrid2D& occ) {
  const double cells = static_cast<double>(occ.geometry.cells());
  state.counters["side_m"] = static_cast<double>(state.range(0));
  state.counters["cells_M"] = cells / 1e6;
  // The field in the default layout (FieldParams), as built for this building.
  state.counters["field_MB"] =
      static_cast<double>(buildingField(static_cast<double>(state.range(0))).memoryBytes()) / 1e6;
  state.counters["occupancy_MB"] = cells / 1e6;
}

void BM_FieldBuildMapSize(benchmark::State& state) {
  const double side = static_cast<double>(state.range(0));
  const pm::field::OccupancyGrid2D& occ = building(side).occupancy;
  double peak = -1.0;
  for (auto _ : state) {
    state.PauseTiming();
    const bool rss = resetPeakRss();
    state.ResumeTiming();
    auto f = pm::field::GridField2D::build(occ, {2.0});
    benchmark::DoNotOptimize(f);
    state.PauseTiming();
    if (rss) peak = std::max(peak, peakRssMb());
    state.ResumeTiming();
  }
  mapCounters(state, occ);
  if (peak > 0) state.counters["peak_rss_MB"] = peak;
  state.counters["ns_per_cell"] = benchmark::Counter(
      static_cast<double>(occ.geometry.cells()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldBuildMapSize)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond);

void BM_MapLoadMapSize(benchmark::State& state) {
  const double side = static_cast<double>(state.range(0));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("pm_bench_building_" + std::to_string(state.range(0)) + ".pmmap"))
                               .string();
  {
    pm::mapfile::MapData m;
    m.occupancy = building(side).occupancy;
    m.field = buildingField(side);
    m.meta.source = "bench_scaling building";
    pm::mapfile::writePmMap(path, m);
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  for (auto _ : state) {
    pm::mapfile::MapData m = pm::mapfile::readPmMap(path);
    benchmark::DoNotOptimize(m);
  }
  std::remove(path.c_str());
  mapCounters(state, building(side).occupancy);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_MapLoadMapSize)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond);

// The same 361-point match in the middle of every building: does a larger map (rows 64 KB
// apart at 200 m) make the lookups slower?
void BM_MatchMapSize(benchmark::State& state) {
  const double side = static_cast<double>(state.range(0));
  const pm::field::GridField2D& field = buildingField(side);
  // Inside the room nearest the centre, 1 m from its lower-left corner.
  const double step = side / std::max(1, static_cast<int>(std::round(side / 5.0)));
  const double cx = std::floor(0.5 * side / step) * step + 1.0;
  const pm::Pose2D truth{cx, cx + 0.2, 0.4};
  const pm::PointCloud pts = scan(building(side).world, truth, 361, 180.0);
  pm::match::PerfectMatcher matcher;
  const pm::Pose2D start{truth.x + 0.1, truth.y - 0.1, truth.theta + pm::deg2rad(3.0)};
  int iterations = 0;
  for (auto _ : state) {
    auto r = matcher.match(field, pts, start);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  mapCounters(state, building(side).occupancy);
  state.counters["points"] = static_cast<double>(pts.cols());
  state.counters["rprop_iterations"] = iterations;
}
BENCHMARK(BM_MatchMapSize)
    ->Arg(10)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond);

// --- global localisation (METHOD §4) ----------------------------------------------------

// Cycles of a fresh GlobalLocalizer without compass (12 headings per grid position) on a
// robot standing at `truth`: the first cycle lays and matches every hypothesis, the later
// ones match the survivors. Time per cycle over the first `cycles`.
void runGlobal(benchmark::State& state, const pm::field::GridField2D& field,
               const pm::field::OccupancyGrid2D& occ, const pm::sim::World& world,
               const pm::Pose2D& truth, const pm::global::GlobalParams& params, int cycles) {
  const pm::PointCloud pts = scan(world, truth, 361, 180.0);
  std::size_t hypotheses = 0, live_after = 0;
  for (auto _ : state) {
    state.PauseTiming();
    pm::global::GlobalLocalizer g(field, params);
    g.start(occ, {}, /*use_compass=*/false);
    state.ResumeTiming();
    for (int c = 0; c < cycles; ++c) {
      const pm::global::GlobalCycle r = g.addScan(0.2 * c, pts);
      if (c == 0) hypotheses = r.hypotheses.size();
      live_after = r.live;
      benchmark::DoNotOptimize(r);
    }
  }
  state.counters["hypotheses"] = static_cast<double>(hypotheses);
  state.counters["live_after"] = static_cast<double>(live_after);
  state.counters["hyp_KB"] = hypotheses * sizeof(pm::global::Hypothesis) / 1e3;
  state.counters["cycles"] = cycles;
  state.counters["s_per_cycle"] =
      benchmark::Counter(static_cast<double>(cycles) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // Per hypothesis laid and cycle.
  state.counters["s_per_hyp_cycle"] = benchmark::Counter(
      static_cast<double>(hypotheses) * cycles * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// N hypotheses on one map (the 12 x 8 m rooms): the grid spacing sets N.
void BM_GlobalCycleHypotheses(benchmark::State& state) {
  static const pm::sim::World world = pm::sim::roomsWorld();
  static const pm::field::OccupancyGrid2D occ = pm::sim::rasterize(world, kRes, 0.5);
  static const pm::field::GridField2D field = pm::field::GridField2D::build(occ, {2.0});
  pm::global::GlobalParams p;
  p.grid_spacing_m = static_cast<double>(state.range(0)) / 100.0;
  state.counters["spacing_m"] = p.grid_spacing_m;
  runGlobal(state, field, occ, world, {5.0, 4.0, 0.3}, p, 1);
}
BENCHMARK(BM_GlobalCycleHypotheses)
    ->Arg(200)
    ->Arg(100)
    ->Arg(50)
    ->Arg(25)
    ->Unit(benchmark::kMillisecond);

// Map area at the default 2 m spacing: hypotheses grow with the free area. Arg 1:
// first_cycle_max_hypotheses (-1 = the default; 0 = every hypothesis laid, as before
// issue 26's screen).
void BM_GlobalCycleMapSize(benchmark::State& state) {
  const double side = static_cast<double>(state.range(0));
  Building& b = building(side);
  const pm::field::GridField2D& field = buildingField(side);
  const double step = side / std::max(1, static_cast<int>(std::round(side / 5.0)));
  const double cx = std::floor(0.5 * side / step) * step + 1.0;
  mapCounters(state, b.occupancy);
  pm::global::GlobalParams p;
  if (state.range(1) >= 0) p.first_cycle_max_hypotheses = static_cast<int>(state.range(1));
  state.counters["first_cycle_max_hypotheses"] = p.first_cycle_max_hypotheses;
  runGlobal(state, field, b.occupancy, b.world, {cx, cx + 0.2, 0.4}, p, 5);
}
BENCHMARK(BM_GlobalCycleMapSize)
    ->Args({10, -1})
    ->Args({25, -1})
    ->Args({50, -1})
    ->Args({100, -1})
    ->Args({100, 0})
    ->Args({200, -1})
    ->Args({200, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
