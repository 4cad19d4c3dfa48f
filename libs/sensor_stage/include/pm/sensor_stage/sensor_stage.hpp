#pragma once
// The one sensor stage of a run, chosen from the config (METHOD §5, CONVENTIONS §16):
// what the sensor delivers in (a laser scan, a camera image; issue 25 adds a point
// cloud), points in the vehicle frame out. pm-localize, pm-robot (live and replay) and a
// middleware shell (the ROS node) all take their stage from makeSensorStage, and check
// the map and the log against it with the functions below, so the choice of stage and
// its checks are written once.
//
//   config has           stage           steps are        map
//   neither below        planar laser    laser scans      2D or 3D
//   [tilting_laser]      tilting laser   laser scans      3D (an OctoMap's field)
//   [lidar3d]            3D lidar        point clouds     3D (an OctoMap's field)
//   [mirror] ...         MSL camera      camera images    the field's
//
// No I/O in the stages themselves: a logged camera frame is read from its file by
// stepPoints (below, for replayed steps), a live one comes as pixels.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include "pm/common/pose.hpp"
#include "pm/config/config.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/replay/replay.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::sensor_stage {

// What a stage takes as its steps (kPoints: a 3D lidar's sweeps, docs/lidar3d.md).
enum class StepInput { kLaserScan, kImage, kPoints };

// A 3D lidar's sweep: points in the sensor's frame, their times, the sensor's pose in the
// vehicle frame and the odometry before it (pm/sensors/lidar3d.hpp).
using PointScan = sensors::PointSweep;

// A reading the stage cannot use (a tilting laser's pose that is no tilt of its mount, a
// camera frame of another size than the first). The caller names the file and the entry.
class StageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SensorStage {
 public:
  virtual ~SensorStage() = default;
  virtual const char* name() const = 0;  // "planar laser", "tilting laser", "3D lidar", "MSL camera"
  virtual StepInput stepInput() const = 0;

  // A laser scan -> vehicle-frame points. `measured_tilt_rad`: a live tilting laser's
  // servo tilt at the scan's time; without it the tilt is read back from the scan's 6-DoF
  // sensor pose (a logged scan). Throws StageError; a stage whose steps are not scans
  // throws std::logic_error.
  virtual PointCloud fromScan(const sensors::LaserScan& scan,
                              std::optional<double> measured_tilt_rad = std::nullopt);
  // An 8-bit BGR camera image -> vehicle-frame points. Throws StageError (size or type
  // unlike the first image's); std::logic_error for a stage whose steps are not images.
  virtual PointCloud fromImage(const cv::Mat& bgr);
  // A 3D lidar's sweep -> vehicle-frame points (the 3D lidar's stage; the others throw
  // std::logic_error).
  virtual PointCloud fromPoints(const PointScan& scan);

  // Whether a replayed event is one of this stage's steps (a scan for the lasers, an
  // image for the camera; odometry and compass never are).
  bool isStep(const replay::ReplayEvent& e) const;
};

// Where the inputs came from, for the messages.
struct StageNames {
  std::string config;  // the config file ("" = built-in defaults)
  std::string map;     // the .pmmap (or a map received from a topic: its name)
  std::string lut;     // a colour table file for the camera (pm-localize --lut); "" = [lut] boxes
};

// The stage the config's sections choose. A LUT file without a camera config is an
// io::InputError naming the config (or the LUT when no config was given).
std::unique_ptr<SensorStage> makeSensorStage(const config::LocalizeConfig& cfg,
                                             const StageNames& names);

// The map against the config (io::InputError naming the file): METHOD §1 needs the
// field's d_max >= [match] lc_m; the tilting laser needs a 3D map.
void checkMap(const config::LocalizeConfig& cfg, const mapfile::MapData& map,
              const StageNames& names);

// A log to replay must be a file or a ROS 2 bag folder: anything else (a missing path, a
// plain directory) is an io::InputError naming it before any reader is tried.
void requireLog(const std::string& path);

// The steps of a whole loaded log for this stage; a log without one step (no camera image
// for the camera; no scan for a laser, unless the log broke off) is an io::InputError
// naming the log.
std::size_t countSteps(const SensorStage& stage, const replay::ReplayLog& log);
// What that error says for a laser stage (also for a streamed log found empty at its end).
std::string noStepsMessage(const SensorStage& stage);

// One replayed step through the stage: a scan as it is, an image read from the log's
// external file or its embedded pixels (msl::logFrame). A StageError becomes an
// io::InputError naming `log` and the event's place in it.
PointCloud stepPoints(SensorStage& stage, const replay::ReplayEvent& e, const std::string& log);

}  // namespace pm::sensor_stage
