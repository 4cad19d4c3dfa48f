// A rawlog's own compass (CObservationIMU with a yaw) through pm::mrpt_io and the replay:
// only when asked for, chosen by label. Rawlogs are written here with MRPT's own classes.
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>

#include <filesystem>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/replay/replay.hpp"

namespace pm::replay {
namespace {

// The compass events of a log, in file order.
std::vector<ReplayEvent> compassEvents(const ReplayLog& log) {
  std::vector<ReplayEvent> out;
  for (const ReplayEvent& e : log.events) {
    if (e.type == ReplayEvent::Type::kCompass) out.push_back(e);
  }
  return out;
}

// A rawlog: odometry, scan and IMU observations; IMUs labelled "IMU_A" (yaw set), "IMU_B"
// (yaw set, only when `two`), "GYRO" (no yaw).
std::string writeImuRawlog(const std::string& name, bool two) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / name).string();
  mrpt::io::CFileGZOutputStream f(path);
  auto ar = mrpt::serialization::archiveFrom(f);
  for (int k = 0; k < 5; ++k) {
    const double t = 1000.0 + 0.1 * k;
    auto odo = std::make_shared<mrpt::obs::CObservationOdometry>();
    odo->sensorLabel = "ODOMETRY";
    odo->timestamp = mrpt::Clock::fromDouble(t);
    odo->odometry = mrpt::poses::CPose2D(0.1 * k, 0.0, 0.0);
    ar << *odo;
    auto imu = std::make_shared<mrpt::obs::CObservationIMU>();
    imu->sensorLabel = "IMU_A";
    imu->timestamp = mrpt::Clock::fromDouble(t + 0.01);
    imu->set(mrpt::obs::IMU_YAW, 0.5 + 0.1 * k);
    ar << *imu;
    if (two) {
      auto b = std::make_shared<mrpt::obs::CObservationIMU>();
      b->sensorLabel = "IMU_B";
      b->timestamp = mrpt::Clock::fromDouble(t + 0.02);
      b->set(mrpt::obs::IMU_YAW, -1.0);
      ar << *b;
    }
    auto gyro = std::make_shared<mrpt::obs::CObservationIMU>();
    gyro->sensorLabel = "GYRO";
    gyro->timestamp = mrpt::Clock::fromDouble(t + 0.03);
    gyro->set(mrpt::obs::IMU_YAW_VEL, 0.2);
    ar << *gyro;
    auto scan = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
    scan->sensorLabel = "LASER";
    scan->timestamp = mrpt::Clock::fromDouble(t + 0.05);
    scan->aperture = static_cast<float>(kPi);
    scan->maxRange = 30.0f;
    scan->resizeScan(3);
    for (std::size_t i = 0; i < 3; ++i) {
      scan->setScanRange(i, 2.0f);
      scan->setScanRangeValidity(i, true);
    }
    ar << *scan;
  }
  return path;
}

TEST(RawlogCompass, ImuYawBecomesCompassEventsOnlyWhenAskedFor) {
  const std::string path = writeImuRawlog("pm_global_imu.rawlog", false);
  // Default: no compass events, but the label is listed.
  const mrpt_io::RawlogContents plain = mrpt_io::readRawlog(path);
  EXPECT_EQ(plain.compass_labels, std::vector<std::string>{"IMU_A"});
  for (const mrpt_io::LogEvent& e : plain.events) {
    EXPECT_NE(e.type, mrpt_io::LogEvent::Type::kCompass);
  }
  const ReplayLog no = loadReplayLog(path, ReplayParams{});
  EXPECT_FALSE(no.has_compass);

  ReplayCompassOptions opts;
  opts.read = true;
  const ReplayLog log = loadReplayLog(path, ReplayParams{}, opts);
  EXPECT_TRUE(log.has_compass);
  const std::vector<ReplayEvent> c = compassEvents(log);
  ASSERT_EQ(c.size(), 5u);  // the IMU without a yaw gives none
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(c[k].compass_heading_rad, 0.5 + 0.1 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(c[k].t, 1000.0 + 0.1 * static_cast<double>(k) + 0.01, 1e-5);
  }
  // In file order: odometry, compass, scan.
  ASSERT_EQ(log.events.size(), 15u);
  EXPECT_EQ(log.events[1].type, ReplayEvent::Type::kCompass);
  EXPECT_EQ(log.events[2].type, ReplayEvent::Type::kScan);
}

TEST(RawlogCompass, SeveralCompassesNeedALabel) {
  const std::string path = writeImuRawlog("pm_global_two_imu.rawlog", true);
  ReplayCompassOptions opts;
  opts.read = true;
  try {
    loadReplayLog(path, ReplayParams{}, opts);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'IMU_A', 'IMU_B'"), std::string::npos) << e.what();
  }
  opts.label = "IMU_B";
  const std::vector<ReplayEvent> b = compassEvents(loadReplayLog(path, ReplayParams{}, opts));
  ASSERT_EQ(b.size(), 5u);
  EXPECT_NEAR(b[0].compass_heading_rad, -1.0, 1e-12);
  opts.label = "GYRO";  // has no yaw: not a compass
  EXPECT_THROW(loadReplayLog(path, ReplayParams{}, opts), io::InputError);
}

}  // namespace
}  // namespace pm::replay
