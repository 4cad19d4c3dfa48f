// Global localisation on the Intel log on 1 and 2 threads ([global] threads): the first
// cycle (2712 hypotheses laid and matched without a compass) and the whole way to the
// decision over the log's first 1500 scans. Real time and the process' CPU time (all
// threads); docs/performance.md "Whole process". The same results either way is a test
// (libs/global/tests/threads_test.cpp), not this program's business.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "pm/config/config.hpp"
#include "pm/global/global_localizer.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/replay/replay.hpp"

namespace {

struct Inputs {
  pm::config::LocalizeConfig cfg;
  pm::mapfile::MapData map;
  std::vector<pm::replay::ReplayEvent> events;  // the first 1500 scans and their odometry
  Inputs() {
    cfg = pm::config::loadLocalizeConfig(PM_SOURCE_DIR "/configs/radish.ini");
    pm::mapbuild::BuildParams p;
    p.resolution_m = 0.05;
    map = pm::mapbuild::buildMap(PM_SHARED_DATASETS "/radish/intel-corrected.log.gz", p);
    pm::replay::CarmenLogSource log(PM_SHARED_DATASETS "/radish/intel.clf.bz2", cfg.replay);
    std::size_t scans = 0;
    while (scans < 1500) {
      std::optional<pm::replay::ReplayEvent> e = log.next();
      if (!e) break;
      scans += e->type == pm::replay::ReplayEvent::Type::kScan;
      events.push_back(std::move(*e));
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

// Feeds the events from the start; stops after `max_cycles` cycles or at the decision.
int run(int threads, int max_cycles) {
  const Inputs& in = inputs();
  pm::global::GlobalParams gp = in.cfg.localizer.global;
  gp.threads = threads;
  pm::global::GlobalLocalizer g(in.map.matchField(), gp, in.cfg.localizer.tracking.match,
                                in.cfg.localizer.tracking.odometry);
  bool started = false;
  int cycles = 0;
  for (const pm::replay::ReplayEvent& e : in.events) {
    if (e.type == pm::replay::ReplayEvent::Type::kOdometry) {
      g.addOdometry(e.t, e.odometry);
      continue;
    }
    if (!started) {
      g.start(in.map.occupancy, {}, /*use_compass=*/false);
      started = true;
    }
    const pm::global::GlobalCycle c = g.addScan(e.t, pm::sensors::laserScanToPoints(e.scan, in.cfg.laser));
    if (++cycles >= max_cycles || c.decision) break;
  }
  return cycles;
}

void BM_GlobalFirstCycle(benchmark::State& state) {
  inputs();
  for (auto _ : state) benchmark::DoNotOptimize(run(static_cast<int>(state.range(0)), 1));
}
BENCHMARK(BM_GlobalFirstCycle)
    ->Arg(1)->Arg(2)->ArgName("threads")
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_GlobalToDecision(benchmark::State& state) {
  inputs();
  int cycles = 0;
  for (auto _ : state) cycles = run(static_cast<int>(state.range(0)), 1 << 30);
  state.counters["cycles"] = cycles;
}
BENCHMARK(BM_GlobalToDecision)
    ->Arg(1)->Arg(2)->ArgName("threads")->Iterations(1)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
