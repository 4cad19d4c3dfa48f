// Building the Intel map at 0.05 m from its corrected log, and loading the result.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "pm/mapbuild/build.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace {

const char* kIntel = PM_SHARED_DATASETS "/radish/intel-corrected.log.gz";

pm::mapbuild::BuildParams intelParams() {
  pm::mapbuild::BuildParams p;
  p.resolution_m = 0.05;
  return p;
}

void BM_BuildIntelMap(benchmark::State& state) {
  for (auto _ : state) {
    pm::mapfile::MapData m = pm::mapbuild::buildMap(kIntel, intelParams());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BuildIntelMap)->Unit(benchmark::kMillisecond);

void BM_LoadIntelMap(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "pm_bench_intel.pmmap").string();
  pm::mapfile::writePmMap(path, pm::mapbuild::buildMap(kIntel, intelParams()));
  for (auto _ : state) {
    pm::mapfile::MapData m = pm::mapfile::readPmMap(path);
    benchmark::DoNotOptimize(m);
  }
  state.SetBytesProcessed(state.iterations() *
                          std::int64_t(std::filesystem::file_size(path)));
  std::remove(path.c_str());
}
BENCHMARK(BM_LoadIntelMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
