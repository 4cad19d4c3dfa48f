// The one sensor stage: chosen from the config's sections, each stage's points (by hand
// for the planar laser; the tilting stage against the functions of pm/sensors it wraps,
// which libs/sensors/tests check against MRPT), and the checks of the map and the log.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/io/error.hpp"
#include "pm/sensor_stage/sensor_stage.hpp"
#include "pm/sensors/lidar3d.hpp"
#include "pm/sensors/tilting_laser.hpp"

namespace pm::sensor_stage {
namespace {

using replay::ReplayEvent;

const StageNames kNames{"site.ini", "site.pmmap", ""};

// A 2D map of 10 x 10 cells of 0.1 m with one occupied cell, its field capped at d_max.
mapfile::MapData map2D(double d_max) {
  mapfile::MapData m;
  m.occupancy = field::OccupancyGrid2D({10, 10, 0.1, 0.0, 0.0}, field::kFree);
  m.occupancy.state[m.occupancy.geometry.index(5, 5)] = field::kOccupied;
  m.field = field::GridField2D::build(m.occupancy, {d_max});
  return m;
}

mapfile::MapData map3D() {
  mapfile::MapData m;
  field::OccupiedVoxels3D v;
  v.geometry = {10, 10, 4, 0.1, 0.0, 0.0, 1.8};
  v.add(5, 5, 1);
  m.field3d = field::GridField3D::build(v, {2.0});
  m.occupancy = field::OccupancyGrid2D(v.geometry.planar(), field::kFree);
  return m;
}

// The MSL camera's sections as shipped (the mirror needs its calibration marks).
config::LocalizeConfig mslConfig() {
  return config::loadLocalizeConfig(std::string(PM_SOURCE_DIR) + "/configs/msl.ini");
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SensorStage, TheConfigsSectionsChooseTheStage) {
  config::LocalizeConfig planar;
  EXPECT_STREQ(makeSensorStage(planar, kNames)->name(), "planar laser");
  config::LocalizeConfig tilting;
  tilting.tilting.emplace();
  EXPECT_STREQ(makeSensorStage(tilting, kNames)->name(), "tilting laser");
  config::LocalizeConfig camera = mslConfig();
  camera.tilting.emplace();  // the camera's frames are the steps whatever else is there
  const auto stage = makeSensorStage(camera, kNames);
  EXPECT_STREQ(stage->name(), "MSL camera");
  EXPECT_EQ(stage->stepInput(), StepInput::kImage);
}

TEST(SensorStage, PlanarLaserPointsAreTheBeamsThroughTheMount) {
  config::LocalizeConfig cfg;
  cfg.laser.range_min_m = 0.5;
  const auto stage = makeSensorStage(cfg, kNames);
  sensors::LaserScan s;
  s.angle_start_rad = -kPi / 2;
  s.angle_step_rad = kPi / 2;
  s.range_max_m = 10.0;
  s.ranges = {1.0f, 2.0f, 3.0f, 0.3f};  // the fourth is below range_min_m
  s.sensor_pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  const PointCloud p = stage->fromScan(s);
  ASSERT_EQ(p.cols(), 3);
  // Worked by hand: beam i at -90 + 90 i degrees, then +0.5 m in x.
  EXPECT_NEAR(p(0, 0), 0.5, 1e-6);
  EXPECT_NEAR(p(1, 0), -1.0, 1e-6);
  EXPECT_NEAR(p(0, 1), 2.5, 1e-6);
  EXPECT_NEAR(p(1, 1), 0.0, 1e-6);
  EXPECT_NEAR(p(0, 2), 0.5, 1e-6);
  EXPECT_NEAR(p(1, 2), 3.0, 1e-6);
  EXPECT_THROW(stage->fromImage(cv::Mat(4, 4, CV_8UC3)), std::logic_error);
  EXPECT_THROW(stage->fromPoints(PointScan{}), std::logic_error);  // issue 25's seam
}

sensors::LaserScan tiltedScan(const sensors::TiltingLaserParams& p, double tilt, double t) {
  sensors::LaserScan s;
  s.t = t;
  s.angle_start_rad = -kPi / 2;
  s.angle_step_rad = kPi / 180;
  s.range_max_m = 30.0;
  s.ranges.assign(181, 4.0f);
  s.sensor_pose = sensors::vehicleFromLaser(p, tilt);
  return s;
}

TEST(SensorStage, TiltingLaserReadsALoggedTiltOrTakesAMeasuredOne) {
  config::LocalizeConfig cfg;
  cfg.tilting.emplace();
  cfg.tilting->z_min_m = 0.0;
  const sensors::TiltingLaserParams& p = *cfg.tilting;
  const auto logged = makeSensorStage(cfg, kNames);
  const auto measured = makeSensorStage(cfg, kNames);
  sensors::TiltRateEstimator rates_logged(p), rates_measured(p);
  for (int k = 0; k < 4; ++k) {
    const double tilt = -0.1 * k;
    const sensors::LaserScan s = tiltedScan(p, tilt, 0.1 * k);
    const PointCloud a = logged->fromScan(s);
    const PointCloud want_a = sensors::loggedTiltingScanToPoints(s, p, rates_logged).points;
    ASSERT_EQ(a.cols(), want_a.cols()) << k;
    EXPECT_TRUE(a.isApprox(want_a)) << k;
    const PointCloud b = measured->fromScan(s, tilt);
    const PointCloud want_b = sensors::measuredTiltingScanToPoints(s, tilt, p, rates_measured);
    ASSERT_EQ(b.cols(), want_b.cols()) << k;
    EXPECT_TRUE(b.isApprox(want_b)) << k;
    if (k == 0) {
      EXPECT_EQ(a.cols(), 0);  // no sweep direction yet
    } else {
      EXPECT_GT(a.cols(), 0);
    }
  }
  // A planar laser's pose is no tilt of this mount: a StageError that says so.
  sensors::LaserScan flat = tiltedScan(p, 0.0, 1.0);
  flat.sensor_pose = Eigen::Isometry3d::Identity();
  EXPECT_THROW(logged->fromScan(flat), StageError);
}

TEST(SensorStage, ACameraFrameOfAnotherSizeIsAStageError) {
  const config::LocalizeConfig cfg = mslConfig();
  const auto stage = makeSensorStage(cfg, kNames);
  EXPECT_NO_THROW(stage->fromImage(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0))));
  EXPECT_THROW(stage->fromImage(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0))), StageError);
  EXPECT_THROW(stage->fromScan(sensors::LaserScan{}), std::logic_error);
}

TEST(SensorStage, ALutWithoutACameraConfigNamesTheConfig) {
  config::LocalizeConfig cfg;
  const std::string e = errorOf([&] { makeSensorStage(cfg, {"radish.ini", "m.pmmap", "c.lut"}); });
  EXPECT_EQ(e, "radish.ini: --lut needs a config with the camera's [mirror] section (configs/msl.ini)");
  const std::string no_config = errorOf([&] { makeSensorStage(cfg, {"", "m.pmmap", "c.lut"}); });
  EXPECT_EQ(no_config.rfind("c.lut: ", 0), 0u) << no_config;
}

TEST(SensorStage, TheMapsDMaxMustReachLcAndTheTiltingLaserNeedsA3DMap) {
  config::LocalizeConfig cfg;
  cfg.localizer.tracking.match.lc_m = 1.0;
  EXPECT_NO_THROW(checkMap(cfg, map2D(1.0), kNames));
  EXPECT_EQ(errorOf([&] { checkMap(cfg, map2D(0.5), kNames); }),
            "site.ini:[match] lc_m: Lc = 1 m exceeds the map's d_max = 0.5 m (site.pmmap); "
            "rebuild the map with --d-max >= Lc");
  cfg.tilting.emplace();
  EXPECT_EQ(errorOf([&] { checkMap(cfg, map2D(2.0), kNames); }),
            "site.pmmap: a 2D map, but the config's [tilting_laser] stage needs the 3D field of "
            "an OctoMap (pm-map-build MAP.bt)");
  EXPECT_NO_THROW(checkMap(cfg, map3D(), kNames));
}

TEST(SensorStage, StepsAreTheStagesInputsAndACameraNeedsImagesInTheLog) {
  replay::ReplayLog log;
  log.file = "run.rawlog";
  for (const auto type : {ReplayEvent::Type::kOdometry, ReplayEvent::Type::kScan,
                          ReplayEvent::Type::kCompass, ReplayEvent::Type::kScan}) {
    ReplayEvent e;
    e.type = type;
    log.events.push_back(e);
  }
  config::LocalizeConfig laser;
  EXPECT_EQ(countSteps(*makeSensorStage(laser, kNames), log), 2u);
  const auto stage = makeSensorStage(mslConfig(), kNames);
  EXPECT_FALSE(stage->isStep(log.events[1]));
  EXPECT_EQ(errorOf([&] { countSteps(*stage, log); }),
            "run.rawlog: the config describes a camera ([mirror]) but the log holds no camera "
            "image (CObservationImage)");
  ReplayEvent image;
  image.type = ReplayEvent::Type::kImage;
  log.events.push_back(image);
  EXPECT_TRUE(stage->isStep(image));
  EXPECT_EQ(countSteps(*stage, log), 1u);
}

TEST(SensorStage, AReplayedStepsStageErrorNamesTheLogAndTheEntry) {
  config::LocalizeConfig cfg;
  cfg.tilting.emplace();
  const auto stage = makeSensorStage(cfg, kNames);
  ReplayEvent e;
  e.type = ReplayEvent::Type::kScan;
  e.where = "entry 7";
  e.scan = tiltedScan(*cfg.tilting, 0.0, 0.0);
  e.scan.sensor_pose = Eigen::Isometry3d::Identity();
  const std::string msg = errorOf([&] { stepPoints(*stage, e, "run.rawlog"); });
  EXPECT_EQ(msg.rfind("run.rawlog:entry 7: ", 0), 0u) << msg;
}

// The 3D lidar's stage (issue 25): [lidar3d] chooses it, its steps are point clouds, a
// sweep gives what pm/sensors' function gives it (with azimuth times when it has none),
// a log without point clouds and a 2D map are errors that say so.
TEST(SensorStage, TheLidarStageTakesPointCloudsThroughItsSensorsFunction) {
  config::LocalizeConfig cfg;
  cfg.lidar.emplace();
  cfg.lidar->voxel_m = 0.0;
  const auto stage = makeSensorStage(cfg, kNames);
  EXPECT_STREQ(stage->name(), "3D lidar");
  EXPECT_EQ(stage->stepInput(), StepInput::kPoints);
  ReplayEvent e;
  e.type = ReplayEvent::Type::kPoints;
  e.sweep.t = 5.0;
  e.sweep.points.resize(3, 3);
  e.sweep.points << 3, 0, -3,  //
      0, -3, 0,                //
      2, 2.5, 1.0;             // the last one below z_min
  e.sweep.odometry = {{4.9, {0, 0, 0}}, {5.0, {0.1, 0, 0.05}}};
  EXPECT_TRUE(stage->isStep(e));
  ReplayEvent scan;
  scan.type = ReplayEvent::Type::kScan;
  EXPECT_FALSE(stage->isStep(scan));
  const PointCloud got = stepPoints(*stage, e, "run.rawlog");
  sensors::PointSweep timed = e.sweep;
  timed.dt_s = sensors::azimuthTimes(timed.points, *cfg.lidar);
  const PointCloud want = sensors::lidarSweepToPoints(timed, *cfg.lidar);
  ASSERT_EQ(got.cols(), 2);
  EXPECT_EQ(got, want);
  EXPECT_GT((got.col(0) - Eigen::Vector3f(3, 0, 2)).norm(), 0.05f);  // deskewed: it moved
  replay::ReplayLog log;
  log.file = "run.rawlog";
  log.events = {scan};
  EXPECT_EQ(errorOf([&] { countSteps(*stage, log); }),
            "run.rawlog: the config describes a 3D lidar ([lidar3d]) but the log holds no point "
            "cloud (CObservationPointCloud, CObservationVelodyneScan, sensor_msgs/PointCloud2)");
  EXPECT_EQ(errorOf([&] { checkMap(cfg, map2D(2.0), kNames); }),
            "site.pmmap: a 2D map, but the config's [lidar3d] stage needs the 3D field of an "
            "OctoMap (pm-map-build MAP.bt)");
  EXPECT_NO_THROW(checkMap(cfg, map3D(), kNames));
}

}  // namespace
}  // namespace pm::sensor_stage
