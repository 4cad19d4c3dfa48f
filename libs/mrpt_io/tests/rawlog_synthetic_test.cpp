// Rawlogs written here with MRPT's own classes, read back through pm::mrpt_io. Expected
// points come from MRPT's CObservation2DRangeScan -> CSimplePointsMap conversion.

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationPointCloud.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/serialization/CArchive.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_convert.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace {

using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservationOdometry;
using mrpt::serialization::CSerializable;
using pm::mrpt_io::LogEvent;
using pm::mrpt_io::readRawlog;

std::string tempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("pm_mrpt_io_" + name)).string();
}

mrpt::Clock::time_point stamp(double t) { return mrpt::Clock::fromDouble(t); }

// A scan with invalid beams that still hold plausible ranges, so that only the validity
// flags can drop them, and a sensor pose with every degree of freedom set.
std::shared_ptr<CObservation2DRangeScan> makeScan(const std::string& label, bool right_to_left,
                                                  double t) {
  auto s = std::make_shared<CObservation2DRangeScan>();
  s->sensorLabel = label;
  s->timestamp = stamp(t);
  s->aperture = static_cast<float>(pm::deg2rad(270.0));
  s->rightToLeft = right_to_left;
  s->maxRange = 30.0f;
  s->sensorPose = mrpt::poses::CPose3D(0.31, -0.12, 0.45, pm::deg2rad(25.0), pm::deg2rad(4.0),
                                       pm::deg2rad(-3.0));
  const std::size_t n = 181;
  s->resizeScan(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 2.0 + 0.02 * static_cast<double>(i) + 0.7 * std::sin(0.13 * i);
    s->setScanRange(i, static_cast<float>(r));
    s->setScanRangeValidity(i, i % 7 != 3);
  }
  return s;
}

std::shared_ptr<CObservationOdometry> makeOdometry(double t, double x, double y, double phi) {
  auto o = std::make_shared<CObservationOdometry>();
  o->sensorLabel = "ODOMETRY";
  o->timestamp = stamp(t);
  o->odometry = mrpt::poses::CPose2D(x, y, phi);
  return o;
}

std::shared_ptr<mrpt::obs::CActionCollection> makeAction(const mrpt::poses::CPose2D& inc,
                                                         std::optional<double> t) {
  mrpt::obs::CActionRobotMovement2D move;
  move.computeFromOdometry(inc, mrpt::obs::CActionRobotMovement2D::TMotionModelOptions());
  move.timestamp = t ? stamp(*t) : INVALID_TIMESTAMP;
  auto acts = std::make_shared<mrpt::obs::CActionCollection>();
  acts->insert(move);
  return acts;
}

void writeRawlog(const std::string& path, const std::vector<CSerializable::Ptr>& objs,
                 bool gzip) {
  if (gzip) {
    mrpt::io::CFileGZOutputStream f(path);
    auto ar = mrpt::serialization::archiveFrom(f);
    for (const auto& o : objs) ar << *o;
  } else {
    mrpt::io::CFileOutputStream f(path);
    auto ar = mrpt::serialization::archiveFrom(f);
    for (const auto& o : objs) ar << *o;
  }
}

// Keeps the first half of a file plus `extra` bytes.
void truncateCopy(const std::string& from, const std::string& to, std::size_t extra) {
  std::ifstream in(from, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream out(to, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2 + extra));
}

// MRPT's own conversion of a scan into vehicle-frame points.
pm::PointCloud mrptPoints(const CObservation2DRangeScan& scan) {
  mrpt::maps::CSimplePointsMap map;
  map.insertionOptions.minDistBetweenLaserPoints = 0.0f;
  map.loadFromRangeScan(scan);
  pm::PointCloud pts(3, static_cast<Eigen::Index>(map.size()));
  for (std::size_t i = 0; i < map.size(); ++i) {
    float x, y, z;
    map.getPoint(i, x, y, z);
    pts.col(static_cast<Eigen::Index>(i)) << x, y, z;
  }
  return pts;
}

void expectPointsMatchMrpt(const pm::sensors::LaserScan& scan, const CObservation2DRangeScan& obs) {
  pm::sensors::LaserToPointsParams params;
  params.range_min_m = 0.0;
  const pm::PointCloud ours = pm::sensors::laserScanToPoints(scan, params);
  const pm::PointCloud expected = mrptPoints(obs);
  ASSERT_EQ(ours.cols(), expected.cols());
  for (Eigen::Index i = 0; i < ours.cols(); ++i) {
    EXPECT_LT((ours.col(i) - expected.col(i)).norm(), 1e-4f) << "point " << i;
  }
}

std::vector<LogEvent::Type> types(const std::vector<LogEvent>& events) {
  std::vector<LogEvent::Type> out;
  for (const auto& e : events) out.push_back(e.type);
  return out;
}

constexpr auto kOdo = LogEvent::Type::kOdometry;
constexpr auto kScan = LogEvent::Type::kScan;

TEST(MrptConvert, BeamAnglesFollowMrptInBothDirections) {
  for (bool rtl : {true, false}) {
    const auto obs = makeScan("L", rtl, 10.0);
    const auto scan = pm::mrpt_io::toLaserScan(*obs);
    ASSERT_EQ(scan.ranges.size(), obs->getScanSize());
    for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
      EXPECT_NEAR(scan.angle_start_rad + static_cast<double>(i) * scan.angle_step_rad,
                  obs->getScanAngle(i), 1e-5)
          << "rightToLeft=" << rtl << " beam " << i;
      EXPECT_EQ(scan.valid[i] != 0, obs->getScanRangeValidity(i));
      EXPECT_EQ(scan.ranges[i], obs->getScanRange(i));
    }
    EXPECT_EQ(scan.range_max_m, obs->maxRange);
    EXPECT_EQ(scan.label, "L");
    EXPECT_TRUE(scan.sensor_pose.matrix().isApprox(
        obs->sensorPose.getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>().asEigen(),
        1e-12));
  }
}

TEST(MrptConvert, LeftToRightScanStartsOnTheLeftByHand) {
  CObservation2DRangeScan obs;
  obs.aperture = static_cast<float>(pm::kPi);
  obs.rightToLeft = false;
  obs.resizeScanAndAssign(3, 2.0f, true);
  const auto pts = pm::sensors::laserScanToPoints(pm::mrpt_io::toLaserScan(obs), {});
  ASSERT_EQ(pts.cols(), 3);
  EXPECT_LT((pts.col(0) - Eigen::Vector3f(0, 2, 0)).norm(), 1e-5f);   // +90 deg first
  EXPECT_LT((pts.col(1) - Eigen::Vector3f(2, 0, 0)).norm(), 1e-5f);
  EXPECT_LT((pts.col(2) - Eigen::Vector3f(0, -2, 0)).norm(), 1e-5f);  // -90 deg last
}

class ObservationOnly : public ::testing::TestWithParam<bool> {};

TEST_P(ObservationOnly, RoundTripThroughMrptClasses) {
  const bool gzip = GetParam();
  const auto odo1 = makeOdometry(100.00, 1.0, 2.0, 0.3);
  const auto scan_rtl = makeScan("LASER", true, 100.05);
  const auto imu = std::make_shared<mrpt::obs::CObservationIMU>();
  const auto odo2 = makeOdometry(100.10, 1.1, 2.05, 0.35);
  const auto scan_ltr = makeScan("LASER", false, 100.15);
  const std::string path = tempPath(gzip ? "obs_only.rawlog.gz" : "obs_only.rawlog");
  writeRawlog(path, {odo1, scan_rtl, imu, odo2, scan_ltr}, gzip);

  const auto log = readRawlog(path);
  EXPECT_EQ(log.error, "");
  EXPECT_EQ(log.entries, 5u);
  EXPECT_FALSE(log.action_sf_layout);
  EXPECT_TRUE(log.has_odometry);
  EXPECT_EQ(log.laser_labels, std::vector<std::string>{"LASER"});
  ASSERT_EQ(types(log.events), (std::vector<LogEvent::Type>{kOdo, kScan, kOdo, kScan}));
  EXPECT_EQ(log.events[0].where, "entry 0");
  EXPECT_EQ(log.events[1].where, "entry 1");
  EXPECT_EQ(log.events[2].where, "entry 3");
  EXPECT_EQ(log.events[3].where, "entry 4");

  const auto& o1 = log.events[0].odometry;
  EXPECT_EQ(log.events[0].t, mrpt::Clock::toDouble(odo1->timestamp));
  EXPECT_NEAR(o1.x, 1.0, 1e-12);
  EXPECT_NEAR(o1.y, 2.0, 1e-12);
  EXPECT_NEAR(o1.theta, 0.3, 1e-12);
  EXPECT_NEAR(log.events[2].odometry.theta, 0.35, 1e-12);

  EXPECT_EQ(log.events[1].scan.t, mrpt::Clock::toDouble(scan_rtl->timestamp));
  EXPECT_EQ(log.events[1].scan.label, "LASER");
  expectPointsMatchMrpt(log.events[1].scan, *scan_rtl);
  expectPointsMatchMrpt(log.events[3].scan, *scan_ltr);
}

INSTANTIATE_TEST_SUITE_P(PlainAndGzip, ObservationOnly, ::testing::Values(false, true));

TEST(Rawlog, ActionSensoryFrameLayoutAccumulatesIncrements) {
  const std::vector<mrpt::poses::CPose2D> incs = {
      {0.25, 0.02, 0.14}, {0.30, -0.01, -0.05}, {0.10, 0.00, 1.20}};
  const std::vector<std::optional<double>> action_t = {std::nullopt, 200.25, 200.55};
  std::vector<CSerializable::Ptr> objs;
  std::vector<std::shared_ptr<CObservation2DRangeScan>> scans;
  for (std::size_t k = 0; k < incs.size(); ++k) {
    objs.push_back(makeAction(incs[k], action_t[k]));
    auto sf = std::make_shared<mrpt::obs::CSensoryFrame>();
    scans.push_back(makeScan("LMS", k % 2 == 0, 200.1 + 0.3 * static_cast<double>(k)));
    sf->insert(scans.back());
    // Absolute odometry beside increments is a second frame; the reader keeps actions.
    sf->insert(makeOdometry(200.1 + 0.3 * static_cast<double>(k), 50.0, 60.0, 1.0));
    objs.push_back(sf);
  }
  const std::string path = tempPath("action_sf.rawlog");
  writeRawlog(path, objs, true);

  const auto log = readRawlog(path);
  EXPECT_EQ(log.error, "");
  EXPECT_TRUE(log.action_sf_layout);
  EXPECT_TRUE(log.has_odometry);
  EXPECT_EQ(log.entries, 6u);
  ASSERT_EQ(types(log.events),
            (std::vector<LogEvent::Type>{kOdo, kScan, kOdo, kScan, kOdo, kScan}));

  mrpt::poses::CPose2D cumulative;
  for (std::size_t k = 0; k < incs.size(); ++k) {
    cumulative = cumulative + incs[k];
    const LogEvent& odo = log.events[2 * k];
    const LogEvent& scan = log.events[2 * k + 1];
    EXPECT_EQ(odo.where, "entry " + std::to_string(2 * k));
    EXPECT_EQ(scan.where, "entry " + std::to_string(2 * k + 1));
    EXPECT_NEAR(odo.odometry.x, cumulative.x(), 1e-9);
    EXPECT_NEAR(odo.odometry.y, cumulative.y(), 1e-9);
    EXPECT_NEAR(odo.odometry.theta, cumulative.phi(), 1e-9);
    // Without its own timestamp an action takes the time of the sensory frame after it.
    const double expected_t = action_t[k] ? mrpt::Clock::toDouble(stamp(*action_t[k]))
                                          : mrpt::Clock::toDouble(scans[k]->timestamp);
    EXPECT_EQ(odo.t, expected_t);
    expectPointsMatchMrpt(scan.scan, *scans[k]);
  }
}

class Truncated : public ::testing::TestWithParam<bool> {};

TEST_P(Truncated, HalfFileKeepsEventsBeforeTheCut) {
  const bool gzip = GetParam();
  std::vector<CSerializable::Ptr> objs;
  // zlib drops the last partly decoded window (some kB) of a cut gzip stream, so the log
  // is long enough for half of it to still hold many entries.
  for (int k = 0; k < 100; ++k) {
    objs.push_back(makeOdometry(300.0 + k, 0.1 * k, 0.0, 0.0));
    objs.push_back(makeScan("LASER", true, 300.5 + k));
  }
  const std::string full = tempPath(gzip ? "full.rawlog.gz" : "full.rawlog");
  const std::string half = tempPath(gzip ? "half.rawlog.gz" : "half.rawlog");
  writeRawlog(full, objs, gzip);
  // Pairs have equal sizes; the exact middle would be a clean boundary of a shorter log.
  truncateCopy(full, half, 101);

  const auto whole = readRawlog(full);
  ASSERT_EQ(whole.error, "");
  ASSERT_EQ(whole.events.size(), objs.size());

  const auto cut = readRawlog(half);
  ASSERT_NE(cut.error, "");
  RecordProperty("error", cut.error);
  EXPECT_NE(cut.error.find(half), std::string::npos) << cut.error;
  EXPECT_NE(cut.error.find("entry " + std::to_string(cut.entries)), std::string::npos)
      << cut.error;
  EXPECT_GT(cut.entries, 20u);
  EXPECT_LT(cut.entries, objs.size());
  ASSERT_EQ(cut.events.size(), cut.entries);
  for (std::size_t i = 0; i < cut.events.size(); ++i) {
    EXPECT_EQ(cut.events[i].where, whole.events[i].where);
    EXPECT_EQ(cut.events[i].type, whole.events[i].type);
    EXPECT_EQ(cut.events[i].t, whole.events[i].t);
  }
}

INSTANTIATE_TEST_SUITE_P(PlainAndGzip, Truncated, ::testing::Values(false, true));

// The deflate data is complete but the gzip trailer is not: every object reads cleanly,
// so only the gzip check can tell that the file was cut.
TEST(Rawlog, GzipCutInItsTrailerIsAnError) {
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 4; ++k) objs.push_back(makeScan("LASER", true, 600.0 + k));
  const std::string full = tempPath("trailer.rawlog.gz");
  const std::string cut_path = tempPath("trailer_cut.rawlog.gz");
  writeRawlog(full, objs, true);
  const auto size = std::filesystem::file_size(full);
  std::filesystem::copy_file(full, cut_path, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut_path, size - 4);

  const auto log = readRawlog(cut_path);
  EXPECT_EQ(log.events.size(), objs.size());
  EXPECT_NE(log.error.find("entry 4"), std::string::npos) << log.error;
  EXPECT_NE(log.error.find("gzip"), std::string::npos) << log.error;
}

// A file with nothing readable in it is an error naming what it is, never an empty
// log: empty (plain or gzip), text, an image, random bytes, or a rawlog cut inside its
// first object. The message is printable whatever the file held.
std::string thrownBy(const std::string& path) {
  try {
    readRawlog(path);
  } catch (const pm::io::InputError& e) {
    const std::string what = e.what();
    for (const char c : what) EXPECT_TRUE(std::isprint(static_cast<unsigned char>(c))) << what;
    return what;
  }
  ADD_FAILURE() << path << ": no InputError";
  return "";
}

std::string openError(const std::string& path, const std::string& bytes, bool gzip = false) {
  if (gzip) {
    mrpt::io::CFileGZOutputStream out(path);
    out.Write(bytes.data(), bytes.size());
  } else {
    std::ofstream(path, std::ios::binary) << bytes;
  }
  return thrownBy(path);
}

TEST(Rawlog, NothingReadableIsAnErrorThatSaysWhatTheFileHolds) {
  const std::string empty = tempPath("empty.rawlog");
  EXPECT_EQ(openError(empty, ""), empty + ": empty rawlog (it holds no MRPT object)");
  const std::string empty_gz = tempPath("empty.rawlog.gz");
  EXPECT_EQ(openError(empty_gz, "", true), empty_gz + ": empty rawlog (it holds no MRPT object)");
  const std::string text = tempPath("text.rawlog");
  EXPECT_EQ(openError(text, "FLASER 180 1.0 2.0\n"), text + ": not an MRPT rawlog: it holds text");
  const std::string png = tempPath("image.rawlog");
  EXPECT_EQ(openError(png, std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\x02\x80", 20)),
            png + ": not an MRPT rawlog: it holds a PNG image");
  std::mt19937 rng(7);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0x7f);  // no byte looks like a class tag
  garbage[0] = '\x01';
  const std::string noise = tempPath("garbage.rawlog");
  EXPECT_EQ(openError(noise, garbage),
            noise + ": not an MRPT rawlog: its first bytes are no MRPT serialized object");
}

TEST(Rawlog, CutInsideItsFirstEntryIsAnError) {
  const std::string full = tempPath("one.rawlog");
  writeRawlog(full, {makeScan("LASER", true, 700.0)}, false);
  const std::string cut = tempPath("one_cut.rawlog");
  truncateCopy(full, cut, 2);
  const std::string msg = thrownBy(cut);
  EXPECT_NE(msg.find(cut + ":entry 0: the rawlog breaks off inside its first entry"),
            std::string::npos)
      << msg;
}

TEST(Rawlog, MissingFileThrowsInputError) {
  const std::string path = tempPath("does_not_exist.rawlog");
  try {
    readRawlog(path);
    FAIL() << "no exception";
  } catch (const pm::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(Rawlog, SeveralLasersNeedAChoice) {
  std::vector<CSerializable::Ptr> objs;
  for (int k = 0; k < 3; ++k) {
    objs.push_back(makeScan("FRONT", true, 400.0 + k));
    objs.push_back(makeScan("REAR", false, 400.1 + k));
  }
  objs.push_back(makeScan("FRONT", true, 410.0));
  const std::string path = tempPath("two_lasers.rawlog");
  writeRawlog(path, objs, false);

  try {
    readRawlog(path);
    FAIL() << "no exception";
  } catch (const pm::io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'FRONT'"), std::string::npos) << what;
    EXPECT_NE(what.find("'REAR'"), std::string::npos) << what;
  }

  pm::mrpt_io::RawlogReadOptions opts;
  opts.sensor_label = "REAR";
  const auto rear = readRawlog(path, opts);
  EXPECT_EQ(rear.laser_labels, (std::vector<std::string>{"FRONT", "REAR"}));
  ASSERT_EQ(rear.events.size(), 3u);
  for (std::size_t k = 0; k < rear.events.size(); ++k) {
    EXPECT_EQ(rear.events[k].scan.label, "REAR");
    EXPECT_EQ(rear.events[k].where, "entry " + std::to_string(2 * k + 1));
  }
  EXPECT_FALSE(rear.has_odometry);

  opts.sensor_label = "FRONT";
  EXPECT_EQ(readRawlog(path, opts).events.size(), 4u);

  opts.sensor_label = "SIDE";
  try {
    readRawlog(path, opts);
    FAIL() << "no exception";
  } catch (const pm::io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'SIDE'"), std::string::npos) << what;
    EXPECT_NE(what.find("'REAR'"), std::string::npos) << what;
  }
}

TEST(Rawlog, BackwardTimestampsKeepLogOrder) {
  const std::vector<double> times = {500.0, 499.0, 501.0, 498.5};
  std::vector<CSerializable::Ptr> objs;
  for (double t : times) objs.push_back(makeScan("LASER", true, t));
  const std::string path = tempPath("backwards.rawlog");
  writeRawlog(path, objs, false);
  const auto log = readRawlog(path);
  ASSERT_EQ(log.events.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(log.events[i].where, "entry " + std::to_string(i));
    EXPECT_EQ(log.events[i].scan.t, mrpt::Clock::toDouble(stamp(times[i])));
  }
}

}  // namespace

namespace {

// A 3D lidar's sweeps (issue 25): CObservationPointCloud (no per-point times in MRPT 2.5)
// and CObservationVelodyneScan with a stored point cloud and its per-point timestamps;
// each kPoints event carries the odometry handed out before it.
TEST(RawlogPoints, PointCloudsAndVelodyneScansBecomeSweepsWithTheOdometryBefore) {
  const mrpt::poses::CPose3D mount(0.1, -0.2, 0.9, pm::deg2rad(10.0), 0.0, 0.0);
  auto pc = std::make_shared<mrpt::obs::CObservationPointCloud>();
  pc->sensorLabel = "VLP";
  pc->timestamp = stamp(100.1);
  pc->sensorPose = mount;
  auto map = std::make_shared<mrpt::maps::CSimplePointsMap>();
  map->insertPoint(1.0f, 2.0f, 3.0f);
  map->insertPoint(-4.0f, 0.5f, 2.5f);
  pc->pointcloud = map;
  auto vel = std::make_shared<mrpt::obs::CObservationVelodyneScan>();
  vel->sensorLabel = "VLP";
  vel->timestamp = stamp(100.2);
  vel->sensorPose = mount;
  vel->point_cloud.x = {5.0f, 6.0f};
  vel->point_cloud.y = {0.0f, 1.0f};
  vel->point_cloud.z = {2.0f, 2.2f};
  vel->point_cloud.intensity = {1, 2};
  vel->point_cloud.timestamp = {stamp(100.2), stamp(100.25)};
  const std::string path = tempPath("points.rawlog");
  writeRawlog(path, {makeOdometry(100.0, 0, 0, 0), makeOdometry(100.1, 0.1, 0, 0.01), pc,
                     makeOdometry(100.2, 0.2, 0, 0.02), vel},
              false);
  const pm::mrpt_io::RawlogContents c = readRawlog(path);
  EXPECT_EQ(c.error, "");
  EXPECT_EQ(c.lidar_labels, std::vector<std::string>{"VLP"});
  ASSERT_EQ(types(c.events), (std::vector<LogEvent::Type>{kOdo, kOdo, LogEvent::Type::kPoints, kOdo,
                                                          LogEvent::Type::kPoints}));
  const pm::sensors::PointSweep& a = c.events[2].sweep;
  EXPECT_DOUBLE_EQ(c.events[2].t, mrpt::Clock::toDouble(stamp(100.1)));
  EXPECT_EQ(a.label, "VLP");
  ASSERT_EQ(a.points.cols(), 2);
  EXPECT_EQ(a.points.col(1), Eigen::Vector3f(-4.0f, 0.5f, 2.5f));
  EXPECT_TRUE(a.dt_s.empty());
  EXPECT_TRUE(a.sensor_pose.matrix().isApprox(
      mount.getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>().asEigen(), 1e-12));
  ASSERT_EQ(a.odometry.size(), 2u);
  EXPECT_DOUBLE_EQ(a.odometry[1].pose.x, 0.1);
  const pm::sensors::PointSweep& b = c.events[4].sweep;
  ASSERT_EQ(b.points.cols(), 2);
  EXPECT_EQ(b.points.col(1), Eigen::Vector3f(6.0f, 1.0f, 2.2f));
  ASSERT_EQ(b.dt_s.size(), 2u);
  EXPECT_NEAR(b.dt_s[0], 0.0, 1e-6);
  EXPECT_NEAR(b.dt_s[1], 0.05, 1e-6);
  ASSERT_EQ(b.odometry.size(), 3u);
  EXPECT_NEAR(b.odometry[2].pose.theta, 0.02, 1e-12);  // through MRPT's wrapped angle
  // two lidars and none chosen: the choice is asked for, naming the option
  auto other = std::make_shared<mrpt::obs::CObservationPointCloud>(*pc);
  other->sensorLabel = "OS1";
  writeRawlog(path, {pc, other}, false);
  try {
    readRawlog(path);
    ADD_FAILURE() << "no error";
  } catch (const pm::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("several 3D lidars in the log, choose one of 'VLP', 'OS1' "
                                         "(lidar_label in [log])"),
              std::string::npos)
        << e.what();
  }
  pm::mrpt_io::RawlogReadOptions o;
  o.lidar_label = "OS1";
  EXPECT_EQ(readRawlog(path, o).events.size(), 1u);
}

}  // namespace
