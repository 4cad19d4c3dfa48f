// pm-robot's cycle on this machine: the whole loop (replay source, Localizer, UDP
// datagram, JSON-lines log, session rawlog) at the RobVigil period (100 ms) and the MSL
// period (40 ms), with the replay sped up so that one scan arrives per cycle, as on a
// robot whose laser runs at the cycle rate. Reports p50 / p99 / max cycle work time,
// deadline misses and the process's CPU use (CPU time / wall time) over 15 s.
// docs/performance.md has the figures.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pm/io/compressed.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/robot/tool.hpp"

namespace {

const std::string kRadish = std::string(PM_SHARED_DATASETS) + "/radish/";
constexpr double kSeconds = 15.0;

struct Log {
  std::string map, log;
  double scan_period_s = 0.0;
};

std::string tempDir() {
  char tmpl[] = "/tmp/pm_bench_robot_XXXXXX";
  return mkdtemp(tmpl);
}

// The map from the corrected keyframes and the first 1500 scans of the raw log.
Log prepare(const std::string& name, const std::string& raw, const std::string& corrected) {
  Log l;
  const std::string dir = tempDir();
  l.map = dir + "/" + name + ".pmmap";
  std::ostringstream out_sink, err_sink;
  const char* argv[] = {"pm-map-build", corrected.c_str(), "--out", l.map.c_str(), "--quiet"};
  if (pm::mapbuild::runMapBuildTool(5, argv, out_sink, err_sink) != 0) {
    std::fprintf(stderr, "map build failed: %s\n", err_sink.str().c_str());
    std::exit(1);
  }
  std::istringstream in(pm::io::readWholeFile(raw));
  l.log = dir + "/" + name + ".clf";
  std::ofstream out(l.log);
  std::string line;
  int scans = 0;
  double first = -1, last = 0;
  while (scans < 1500 && std::getline(in, line)) {
    out << line << "\n";
    if (line.rfind("FLASER", 0) != 0) continue;
    ++scans;
    std::istringstream f(line);
    std::vector<std::string> tok;
    for (std::string t; f >> t;) tok.push_back(t);
    const double ts = std::stod(tok[tok.size() - 3]);  // ipc_timestamp
    if (first < 0) first = ts;
    last = ts;
  }
  l.scan_period_s = (last - first) / (scans - 1);
  return l;
}

const Log& intel() {
  static const Log l = prepare("intel", kRadish + "intel.clf.bz2", kRadish + "intel-corrected.log.gz");
  return l;
}
const Log& fr079() {
  static const Log l = prepare("fr079", kRadish + "fr079.clf.bz2", kRadish + "freiburg-079-corrected.log.gz");
  return l;
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double after(const std::string& text, const std::string& key) {
  const std::size_t at = text.rfind(key);
  return at == std::string::npos ? -1.0 : std::atof(text.c_str() + at + key.size());
}

void cycle(benchmark::State& state, const Log& log) {
  const double period_ms = static_cast<double>(state.range(0));
  const std::string dir = tempDir();
  const std::string ini = dir + "/robot.ini";
  {
    std::ifstream radish(std::string(PM_SOURCE_DIR) + "/configs/radish.ini");
    std::ofstream o(ini);
    o << radish.rdbuf() << "\n[robot]\nmap = " << log.map << "\nperiod_ms = " << period_ms
      << "\n[replay]\nlog = " << log.log << "\nspeed = " << log.scan_period_s / (period_ms * 1e-3)
      << "\n[udp_out]\nport = 5799\n[output]\njsonl = " << dir << "/poses.jsonl\nsession_rawlog = "
      << dir << "/session.rawlog\n";
  }
  for (auto _ : state) {
    std::ostringstream out, err;
    const std::string duration = std::to_string(kSeconds);
    const char* argv[] = {"pm-robot", "--config", ini.c_str(), "--init", "0,0,0", "--duration", duration.c_str()};
    const double cpu0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    const int code = pm::robot::runRobotTool(7, argv, out, err);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpuSeconds() - cpu0;
    state.SetIterationTime(wall);
    if (code != 0) {
      state.SkipWithError(err.str().c_str());
      break;
    }
    const std::string e = err.str();
    state.counters["p50_ms"] = after(e, "cycle time p50 ");
    state.counters["p99_ms"] = after(e, "p99 ");
    state.counters["max_ms"] = after(e, "max ");
    state.counters["misses"] = after(e, "deadline misses ");
    state.counters["cycles"] = after(e, "cycles ");
    state.counters["steps"] = after(e, "localizer steps ");
    state.counters["cpu_pct"] = 100.0 * cpu / wall;
  }
}

void BM_CycleIntel(benchmark::State& s) { cycle(s, intel()); }
void BM_CycleFr079(benchmark::State& s) { cycle(s, fr079()); }

}  // namespace

BENCHMARK(BM_CycleIntel)->Arg(100)->Arg(40)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_CycleFr079)->Arg(100)->Arg(40)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
