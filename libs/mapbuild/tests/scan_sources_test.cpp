// One occupancy semantics for scans: the same range scans at the same poses give the same
// map whether they arrive as a CARMEN log or as an MRPT simplemap (both go through
// pm::mapbuild's ray caster, scan_grid.hpp). The simplemap is written with MRPT's own
// classes; the scans are pm::sim ranges in the rooms world.
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose3DPDFGaussian.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pm/mapbuild/build.hpp"
#include "pm/sim/world.hpp"
#include "pm_test_util.hpp"
#include "sim_drive.hpp"

namespace pm::mapbuild {
namespace {

constexpr int kBeams = 361;           // 180 deg in 0.5 deg steps, both ends included
constexpr double kNoEcho = 81.91;     // what the Radish logs write for "no return"

struct Keyframe {
  Pose2D pose;
  std::vector<double> ranges;  // as printed in the log
};

// Keyframes along the loop through the rooms world, with the numbers rounded as the
// CARMEN text holds them, so both files carry exactly the same values.
std::vector<Keyframe> keyframes() {
  const sim::World world = sim::roomsWorld();
  sim::ScanParams sp;
  sp.beams = kBeams;
  sp.range_max_m = 30.0;
  std::vector<Keyframe> out;
  const std::vector<test::DriveStep> path = test::drive(2000, 5);
  for (std::size_t k = 0; k < path.size(); k += 120) {
    Keyframe kf;
    char buf[64];
    const auto round = [&buf](double v, const char* f) {
      std::snprintf(buf, sizeof buf, f, v);
      return std::stod(buf);
    };
    kf.pose = {round(path[k].truth.x, "%.6f"), round(path[k].truth.y, "%.6f"),
               round(path[k].truth.theta, "%.6f")};
    for (double r : sim::simulateRanges(world, kf.pose, sp)) {
      kf.ranges.push_back(std::isfinite(r) ? round(r, "%.3f") : kNoEcho);
    }
    out.push_back(kf);
  }
  return out;
}

std::string carmenLog(const std::vector<Keyframe>& kfs) {
  std::string text = "# the same scans as the simplemap\n";
  char buf[64];
  double t = 1000.0;
  for (const Keyframe& kf : kfs) {
    text += "FLASER " + std::to_string(kf.ranges.size());
    for (double r : kf.ranges) {
      std::snprintf(buf, sizeof buf, " %.3f", r);
      text += buf;
    }
    for (int twice = 0; twice < 2; ++twice) {  // laser pose = robot pose (no mounting)
      std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f", kf.pose.x, kf.pose.y, kf.pose.theta);
      text += buf;
    }
    std::snprintf(buf, sizeof buf, " %.6f test %.6f\n", t, t);
    text += buf;
    t += 0.1;
  }
  return text;
}

void writeSimpleMap(const std::vector<Keyframe>& kfs, const std::string& path) {
  mrpt::maps::CSimpleMap sm;
  for (const Keyframe& kf : kfs) {
    auto scan = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
    scan->sensorLabel = "LASER";
    scan->aperture = static_cast<float>(kPi);
    scan->rightToLeft = true;
    scan->maxRange = 81.0f;  // pm-localize's CARMEN no-echo threshold (carmen_range_max_m)
    scan->resizeScan(kf.ranges.size());
    for (std::size_t i = 0; i < kf.ranges.size(); ++i) {
      const bool echo = kf.ranges[i] < kNoEcho;
      scan->setScanRange(i, echo ? static_cast<float>(kf.ranges[i]) : scan->maxRange);
      scan->setScanRangeValidity(i, echo);
    }
    mrpt::obs::CSensoryFrame sf;
    sf.insert(scan);
    sm.insert(mrpt::poses::CPose3DPDFGaussian(
                  mrpt::poses::CPose3D(kf.pose.x, kf.pose.y, 0.0, kf.pose.theta, 0.0, 0.0)),
              sf);
  }
  mrpt::io::CFileGZOutputStream f(path);
  auto ar = mrpt::serialization::archiveFrom(f);
  ar << sm;
}

TEST(ScanSources, CarmenLogAndSimplemapOfTheSameScansGiveTheSameMap) {
  const std::vector<Keyframe> kfs = keyframes();
  ASSERT_GE(kfs.size(), 10u);
  const std::string dir = test::makeTempDir("scan_sources");
  test::writeFile(dir + "/scans.clf", carmenLog(kfs));
  writeSimpleMap(kfs, dir + "/scans.simplemap.gz");

  const BuildParams params;
  const SourceGrid carmen = loadSourceGrid(dir + "/scans.clf", params);
  const SourceGrid mrpt = loadSourceGrid(dir + "/scans.simplemap.gz", params);
  const field::GridGeometry2D& a = carmen.occupancy.geometry;
  const field::GridGeometry2D& b = mrpt.occupancy.geometry;
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_DOUBLE_EQ(a.origin_x, b.origin_x);
  EXPECT_DOUBLE_EQ(a.origin_y, b.origin_y);
  EXPECT_DOUBLE_EQ(a.resolution, b.resolution);
  std::size_t differ = 0, occupied = 0;
  for (std::size_t i = 0; i < carmen.occupancy.state.size(); ++i) {
    differ += carmen.occupancy.state[i] != mrpt.occupancy.state[i];
    occupied += carmen.occupancy.state[i] == field::kOccupied;
  }
  EXPECT_GT(occupied, 500u) << "the scans see the rooms' walls";
  // Cell for cell. (The beam angles agree to float precision only, MRPT storing the
  // aperture as a float, but no beam end of these scans lies that close to a cell edge.)
  EXPECT_EQ(differ, 0u) << differ << " of " << carmen.occupancy.state.size() << " cells differ";
}

}  // namespace
}  // namespace pm::mapbuild
