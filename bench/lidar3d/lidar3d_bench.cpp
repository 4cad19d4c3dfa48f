// One step of the 3D lidar's stage (docs/lidar3d.md) per VLP-16 sweep, on this machine:
// the band (range and z >= 1.8 m), deskew, the voxel selection and evenly thinning to
// 765 points, then Perfect Match of those points in geb079's 3D field, with
// configs/lidar3d.ini's [lidar3d] and the tracker's match parameters (its Lc), from 3 cm /
// 1 deg off the truth (a tracker's prediction; BM_LidarMatchLc1 from 10 cm / 3 deg with
// METHOD's Lc = 1 m, as global localisation matches). The sweep is the 20th of a simulated
// run (pm-simulate robvigil --sensor lidar3d, 25 people, 1 m/s), as the rawlog reader
// delivers it (with its odometry).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "pm/config/config.hpp"
#include "pm/io/tum.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/sensors/lidar3d.hpp"
#include "pm/sim_robvigil/simulate.hpp"

namespace {

const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";

struct Scene {
  pm::mapfile::MapData map;
  pm::sensors::PointSweep sweep;
  pm::Pose2D truth;
  pm::sensors::Lidar3DParams params;  // configs/lidar3d.ini's [lidar3d]
  pm::match::MatchParams match;       // its tracker's: [match] with [tracking] match_lc_m
  pm::Pose2D start;                   // 3 cm / 1 deg off the truth
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const pm::config::LocalizeConfig cfg =
        pm::config::loadLocalizeConfig(std::string(PM_SOURCE_DIR) + "/configs/lidar3d.ini");
    sc.params = *cfg.lidar;
    sc.match = cfg.localizer.tracking.match;
    const double tracker_lc = cfg.localizer.tracking.tracking.match_lc_m;
    if (tracker_lc > 0) sc.match.lc_m = tracker_lc;
    const auto dir = std::filesystem::temp_directory_path() / "pm_bench_lidar3d";
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "geb079.pmmap").string();
    const char* argv[] = {"pm-map-build", kGeb079.c_str(), "--out", out.c_str(), "--quiet"};
    if (pm::mapbuild::runMapBuildTool(5, argv) != 0) std::abort();
    sc.map = pm::mapfile::readPmMap(out);
    pm::sim_robvigil::SimParams p;
    p.sensor = pm::sim_robvigil::SimSensor::kLidar3D;
    p.planar_laser = false;
    p.seconds = 2.5;
    p.people = 25;
    p.speed_m_s = 1.0;
    pm::sim_robvigil::simulate(kGeb079, dir.string(), p);
    const pm::mrpt_io::RawlogContents log = pm::mrpt_io::readRawlog((dir / "log.rawlog").string());
    const std::vector<pm::io::TumPose> truth = pm::io::readTum((dir / "truth.tum").string());
    int n = 0;
    for (const auto& e : log.events) {
      if (e.type != pm::replay::ReplayEvent::Type::kPoints || ++n < 20) continue;
      sc.sweep = e.sweep;
      sc.sweep.dt_s = pm::sensors::azimuthTimes(sc.sweep.points, sc.params);
      for (const auto& t : truth) {
        if (std::abs(t.t - e.t) < 1e-3) sc.truth = t.pose;
      }
      break;
    }
    sc.start = {sc.truth.x + 0.03, sc.truth.y - 0.015, sc.truth.theta + 1.0 * M_PI / 180};
    return sc;
  }();
  return s;
}

void counters(benchmark::State& state, const pm::sensors::LidarSweepStats& st) {
  state.counters["input"] = double(st.input);
  state.counters["in_band"] = double(st.in_band);
  state.counters["voxels"] = double(st.voxels);
  state.counters["kept"] = double(st.kept);
}

// The band alone (no deskew, no selection: every band point copied out).
void BM_LidarBand(benchmark::State& state) {
  const Scene& sc = scene();
  pm::sensors::Lidar3DParams p = sc.params;
  p.deskew = false;
  p.voxel_m = 0.0;
  p.max_points = 1000000;
  pm::sensors::LidarSweepStats st;
  for (auto _ : state) benchmark::DoNotOptimize(pm::sensors::lidarSweepToPoints(sc.sweep, p, &st));
  counters(state, st);
}

// The band and deskew (every band point moved to the newest odometry's pose).
void BM_LidarBandDeskew(benchmark::State& state) {
  const Scene& sc = scene();
  pm::sensors::Lidar3DParams p = sc.params;
  p.voxel_m = 0.0;
  p.max_points = 1000000;
  pm::sensors::LidarSweepStats st;
  for (auto _ : state) benchmark::DoNotOptimize(pm::sensors::lidarSweepToPoints(sc.sweep, p, &st));
  counters(state, st);
}

// The whole stage: band, deskew, voxel grid, thinning to 765.
void BM_LidarStage(benchmark::State& state) {
  const Scene& sc = scene();
  pm::sensors::LidarSweepStats st;
  for (auto _ : state) benchmark::DoNotOptimize(pm::sensors::lidarSweepToPoints(sc.sweep, sc.params, &st));
  counters(state, st);
}

// The stage's points matched in the 3D field by `matcher` from `start`, with the points,
// RPROP's iterations and the error against the truth as counters.
void runMatch(benchmark::State& state, pm::match::PerfectMatcher matcher,
              const pm::Pose2D& start) {
  const Scene& sc = scene();
  const pm::PointCloud pts = pm::sensors::lidarSweepToPoints(sc.sweep, sc.params);
  pm::match::MatchResult r;
  for (auto _ : state) {
    r = matcher.match(sc.map.field3d, pts, start);
    benchmark::DoNotOptimize(r);
  }
  state.counters["points"] = double(pts.cols());
  state.counters["rprop_iterations"] = r.iterations;
  state.counters["error_m"] = std::hypot(r.pose.x - sc.truth.x, r.pose.y - sc.truth.y);
}

// Perfect Match of the stage's points in the 3D field, as the tracker matches.
void BM_LidarMatch(benchmark::State& state) {
  const Scene& sc = scene();
  runMatch(state, pm::match::PerfectMatcher(sc.match), sc.start);
}

// The same points with METHOD's Lc = 1 m from 10 cm / 3 deg off (the figure before the
// tracker's Lc, and how global localisation's hypotheses match).
void BM_LidarMatchLc1(benchmark::State& state) {
  const Scene& sc = scene();
  runMatch(state, pm::match::PerfectMatcher(),
           {sc.truth.x + 0.1, sc.truth.y - 0.05, sc.truth.theta + 3.0 * M_PI / 180});
}

// One step: the stage and the tracker's match.
void BM_LidarStep(benchmark::State& state) {
  const Scene& sc = scene();
  pm::match::PerfectMatcher matcher(sc.match);
  for (auto _ : state) {
    const pm::PointCloud pts = pm::sensors::lidarSweepToPoints(sc.sweep, sc.params);
    benchmark::DoNotOptimize(matcher.match(sc.map.field3d, pts, sc.start));
  }
}

BENCHMARK(BM_LidarBand)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarBandDeskew)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarStage)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarMatch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarMatchLc1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LidarStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
