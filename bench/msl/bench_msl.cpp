// MSL vision and matching speed (docs/performance.md): segmentation and transitions on a
// 656 x 494 camera image rendered by the simulator, and one Perfect Match with 50 points.
#include <benchmark/benchmark.h>

#include <random>

#include "pm/field/grid2d.hpp"
#include "pm/io/ini.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/match/perfect_match.hpp"
#include "pm/msl/camera.hpp"
#include "pm/sim_msl/simulator.hpp"
#include "pm/vision/params.hpp"

namespace {

struct Fixture {
  pm::mapbuild::MslMapSpec spec;
  pm::vision::VisionParams vision;
  cv::Mat image;
  pm::Pose2D truth;
  pm::field::GridField2D field;
  Fixture() {
    spec = pm::mapbuild::loadMslFieldIni(std::string(PM_SOURCE_DIR) + "/configs/msl-field-18x12.ini");
    pm::io::ConfigReader r(pm::io::IniDocument::load(std::string(PM_SOURCE_DIR) + "/configs/msl.ini"));
    pm::vision::readVisionParams(r, vision);
    pm::sim_msl::MslSimParams sp;
    sp.seconds = 1;
    sp.seed = 4;
    pm::sim_msl::MslSimulator sim(spec.field, vision.mirror, sp);
    const auto f = sim.frame(0);
    image = f.image;
    truth = f.truth;
    field = pm::field::GridField2D::build(pm::mapbuild::rasteriseMslField(spec.field, spec.resolution_m), {});
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}
pm::vision::ColourLut table(const Fixture& f, int bits) {
  return pm::vision::ColourLut::fromHsvBoxes(f.vision.lut.boxes(), bits);
}

void BM_SegmentImage(benchmark::State& st) {
  const Fixture& f = fixture();
  const auto lut = table(f, int(st.range(0)));
  cv::Mat classes;
  for (auto _ : st) {
    lut.segment(f.image, classes);
    benchmark::DoNotOptimize(classes.data);
  }
}
BENCHMARK(BM_SegmentImage)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

// The whole frame as the paper counts it: the full class image, then the transitions.
void BM_SegmentAndTransitions(benchmark::State& st) {
  const Fixture& f = fixture();
  const auto lut = table(f, int(st.range(0)));
  const pm::vision::MirrorModel mirror(f.vision.mirror);
  const pm::vision::ScanLines scan(f.vision.scan, mirror, f.image.size());
  cv::Mat classes;
  std::size_t n = 0;
  for (auto _ : st) {
    lut.segment(f.image, classes);
    n = scan.detect(classes).transitions.size();
    benchmark::DoNotOptimize(n);
  }
  st.counters["points"] = double(n);
}
BENCHMARK(BM_SegmentAndTransitions)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

// What pm-localize runs: the table read only at the scan lines' samples.
void BM_TransitionsThroughTheTable(benchmark::State& st) {
  const Fixture& f = fixture();
  pm::msl::MslCamera cam(f.vision, table(f, 6));
  std::size_t n = 0;
  for (auto _ : st) {
    n = cam.process(f.image).transitions.size();
    benchmark::DoNotOptimize(n);
  }
  st.counters["points"] = double(n);
}
BENCHMARK(BM_TransitionsThroughTheTable)->Unit(benchmark::kMicrosecond);

void BM_PerfectMatch50Points(benchmark::State& st) {
  const Fixture& f = fixture();
  pm::msl::MslCamera cam(f.vision, table(f, 6));
  const pm::PointCloud all = cam.process(f.image).points;
  pm::PointCloud pts(3, 50);
  for (int i = 0; i < 50; ++i) pts.col(i) = all.col(i * all.cols() / 50);
  pm::match::PerfectMatcher m;
  const pm::Pose2D start{f.truth.x + 0.1, f.truth.y - 0.1, f.truth.theta + 0.03};
  int iters = 0;
  for (auto _ : st) {
    const auto r = m.match(f.field, pts, start);
    iters = r.iterations;
    benchmark::DoNotOptimize(r.pose.x);
  }
  st.counters["iterations"] = iters;
}
BENCHMARK(BM_PerfectMatch50Points)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
