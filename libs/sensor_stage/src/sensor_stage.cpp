#include "pm/sensor_stage/sensor_stage.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "pm/io/error.hpp"
#include "pm/msl/camera.hpp"
#include "pm/msl/lut_file.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/sensors/lidar3d.hpp"
#include "pm/sensors/tilting_laser.hpp"
#include "pm/io/text.hpp"

namespace pm::sensor_stage {
namespace {

using replay::ReplayEvent;

std::string fmt(const char* f, double a) { return io::formatNumber(f, a); }

class PlanarLaserStage : public SensorStage {
 public:
  explicit PlanarLaserStage(const sensors::LaserToPointsParams& p) : p_(p) {}
  const char* name() const override { return "planar laser"; }
  StepInput stepInput() const override { return StepInput::kLaserScan; }
  PointCloud fromScan(const sensors::LaserScan& scan, std::optional<double>) override {
    return sensors::laserScanToPoints(scan, p_);
  }

 private:
  sensors::LaserToPointsParams p_;
};

// The sweep direction comes from the scan before (TiltRateEstimator), so the stage keeps
// that state from step to step; the first scan gives no points.
class TiltingLaserStage : public SensorStage {
 public:
  explicit TiltingLaserStage(const sensors::TiltingLaserParams& p) : p_(p), rates_(p) {}
  const char* name() const override { return "tilting laser"; }
  StepInput stepInput() const override { return StepInput::kLaserScan; }
  PointCloud fromScan(const sensors::LaserScan& scan, std::optional<double> tilt_rad) override {
    if (tilt_rad) return sensors::measuredTiltingScanToPoints(scan, *tilt_rad, p_, rates_);
    // Logged: the tilt read back from the scan's 6-DoF sensor pose (docs/robvigil.md).
    sensors::LoggedTiltPoints r = sensors::loggedTiltingScanToPoints(scan, p_, rates_);
    if (!r.error.empty()) throw StageError(r.error);
    return std::move(r.points);
  }

 private:
  sensors::TiltingLaserParams p_;
  sensors::TiltRateEstimator rates_;
};

// A 3D lidar's sweep: band, deskew, selection (pm/sensors/lidar3d.hpp). The sweep's
// sensor pose is the log's (rawlog sensorPose, bag tf); sweeps without per-point times
// get them from the azimuth.
class LidarStage : public SensorStage {
 public:
  explicit LidarStage(const sensors::Lidar3DParams& p) : p_(p) { p_.validate(); }
  const char* name() const override { return "3D lidar"; }
  StepInput stepInput() const override { return StepInput::kPoints; }
  PointCloud fromPoints(const PointScan& scan) override {
    if (scan.dt_s.empty() && p_.sweep_period_s > 0) {
      PointScan timed = scan;
      timed.dt_s = sensors::azimuthTimes(scan.points, p_);
      return sensors::lidarSweepToPoints(timed, p_);
    }
    return sensors::lidarSweepToPoints(scan, p_);
  }

 private:
  sensors::Lidar3DParams p_;
};

class CameraStage : public SensorStage {
 public:
  CameraStage(const vision::VisionParams& p, vision::ColourLut lut) : camera_(p, std::move(lut)) {}
  const char* name() const override { return "MSL camera"; }
  StepInput stepInput() const override { return StepInput::kImage; }
  PointCloud fromImage(const cv::Mat& bgr) override {
    try {
      return camera_.process(bgr).points;
    } catch (const std::invalid_argument& bad) {  // size or type unlike the first frame's
      throw StageError(bad.what());
    }
  }

 private:
  msl::MslCamera camera_;
};

}  // namespace

PointCloud SensorStage::fromScan(const sensors::LaserScan&, std::optional<double>) {
  throw std::logic_error(std::string("the ") + name() + " stage takes no laser scans");
}

PointCloud SensorStage::fromImage(const cv::Mat&) {
  throw std::logic_error(std::string("the ") + name() + " stage takes no camera images");
}

PointCloud SensorStage::fromPoints(const PointScan&) {
  throw std::logic_error(std::string("the ") + name() + " stage takes no point clouds");
}

bool SensorStage::isStep(const ReplayEvent& e) const {
  switch (stepInput()) {
    case StepInput::kLaserScan: return e.type == ReplayEvent::Type::kScan;
    case StepInput::kImage: return e.type == ReplayEvent::Type::kImage;
    case StepInput::kPoints: return e.type == ReplayEvent::Type::kPoints;
  }
  return false;
}

std::unique_ptr<SensorStage> makeSensorStage(const config::LocalizeConfig& cfg,
                                             const StageNames& names) {
  if (cfg.vision) {
    const vision::VisionParams& v = *cfg.vision;
    return std::make_unique<CameraStage>(
        v, names.lut.empty() ? vision::ColourLut::fromHsvBoxes(v.lut.boxes(), v.lut.bits_per_channel)
                             : msl::readLutFile(names.lut));
  }
  if (!names.lut.empty()) {
    throw io::InputError(names.config.empty() ? names.lut : names.config, "",
                         "--lut needs a config with the camera's [mirror] section (configs/msl.ini)");
  }
  if (cfg.tilting) return std::make_unique<TiltingLaserStage>(*cfg.tilting);
  if (cfg.lidar) return std::make_unique<LidarStage>(*cfg.lidar);
  return std::make_unique<PlanarLaserStage>(cfg.laser);
}

void checkMap(const config::LocalizeConfig& cfg, const mapfile::MapData& map,
              const StageNames& names) {
  // The field is capped at d_max; METHOD §1 needs d_max >= Lc for the cost to be right.
  const double lc = cfg.localizer.tracking.match.lc_m;
  if (map.dMax() + 1e-6 < lc) {
    throw io::InputError(names.config.empty() ? names.map : names.config, "[match] lc_m",
                         "Lc = " + fmt("%g", lc) + " m exceeds the map's d_max = " +
                             fmt("%g", map.dMax()) + " m (" + names.map +
                             "); rebuild the map with --d-max >= Lc");
  }
  if ((cfg.tilting || cfg.lidar) && !map.is3D()) {
    throw io::InputError(names.map, "", std::string("a 2D map, but the config's ") +
                                            (cfg.lidar ? "[lidar3d]" : "[tilting_laser]") +
                                            " stage needs the 3D field of an OctoMap "
                                            "(pm-map-build MAP.bt)");
  }
}

void requireLog(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) {
    io::requireFile(path);
  } else if (!rosbag::looksLikeBag(path)) {
    throw io::InputError(path, "", "a directory, and not a ROS 2 bag folder");
  }
}

std::size_t countSteps(const SensorStage& stage, const replay::ReplayLog& log) {
  const auto n = static_cast<std::size_t>(std::count_if(
      log.events.begin(), log.events.end(), [&](const ReplayEvent& e) { return stage.isStep(e); }));
  if (n == 0 && stage.stepInput() == StepInput::kPoints && log.error.empty()) {
    throw io::InputError(log.file, "", "the config describes a 3D lidar ([lidar3d]) but the log holds "
                                       "no point cloud (CObservationPointCloud, "
                                       "CObservationVelodyneScan, sensor_msgs/PointCloud2)");
  }
  if (n == 0 && stage.stepInput() == StepInput::kImage) {
    throw io::InputError(log.file, "", "the config describes a camera ([mirror]) but the log holds no "
                                       "camera image (CObservationImage)");
  }
  // A run without a single step would end "successfully" having used nothing of the log
  // (a log cut before its first scan is reported as cut instead).
  if (n == 0 && log.error.empty()) throw io::InputError(log.file, "", noStepsMessage(stage));
  return n;
}

std::string noStepsMessage(const SensorStage& stage) {
  if (stage.stepInput() == StepInput::kPoints) {
    return "the log holds no point cloud for the 3D lidar stage (only odometry, laser scans or "
           "compass records, or none at all)";
  }
  return std::string("the log holds no laser scan for the ") + stage.name() +
         " stage (only odometry or compass records, or none at all)";
}

PointCloud stepPoints(SensorStage& stage, const ReplayEvent& e, const std::string& log) {
  try {
    if (e.type == ReplayEvent::Type::kImage) return stage.fromImage(msl::logFrame(e.image, log, e.where));
    if (e.type == ReplayEvent::Type::kPoints) return stage.fromPoints(e.sweep);
    return stage.fromScan(e.scan);
  } catch (const StageError& bad) {
    throw io::InputError(log, e.where, bad.what());
  }
}

}  // namespace pm::sensor_stage
