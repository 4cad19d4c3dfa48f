#pragma once
// The localiser's INI file -> every stage's params struct, for pm-localize and the
// on-robot program: one section per stage, keys named as the params-struct fields
// (CONVENTIONS §3-4), each section checked by its struct's validate() when read
// (CONVENTIONS §11). Unknown keys and sections are errors.

#include <optional>
#include <string>

#include "pm/io/ini.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/replay/replay.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"
#include "pm/sensors/tilting_laser.hpp"
#include "pm/vision/params.hpp"

namespace pm::config {

struct LocalizeConfig {
  // [tracking], [odometry], [odometry_check], [match], [rprop], [global], [lost]
  localize::LocalizerParams localizer;
  sensors::LaserToPointsParams laser;  // [laser]
  // [tilting_laser]: when the section is present, scans go through the tilting laser's
  // 3D stage (its mount, sweep and z_min) instead of [laser] (docs/robvigil.md).
  std::optional<sensors::TiltingLaserParams> tilting;
  // [lidar3d]: when the section is present, a 3D lidar's sweeps (point clouds) are the
  // steps, through its band, deskew and selection (docs/lidar3d.md).
  std::optional<sensors::Lidar3DParams> lidar;
  replay::ReplayParams replay;         // [log]
  // [lut], [mirror], [scan]: an MSL camera (docs/msl.md). Present when the file has a
  // [mirror] section; the log's camera images are then replayed (replay.read_images).
  std::optional<vision::VisionParams> vision;
};

// [compass] is pm-localize's reference compass (a test aid, --compass reference:REF):
// not the localiser's, so it is read by its own loader in libs/evaluation
// (evaluation::readReferenceCompass, on the same reader before rejectUnknown), and this
// library does not depend on the evaluation code.
inline constexpr const char* kReferenceCompassSection = "compass";

// Sections: [log], [laser], [tilting_laser], [lidar3d], [tracking], [odometry], [odometry_check],
// [match], [rprop], [global], [lost], and for an MSL camera [lut], [mirror], [scan].
void readConfig(io::ConfigReader& reader, LocalizeConfig& config);
// readConfig on the file, then its unknown keys rejected; a [compass] section is allowed
// and left unread (a caller that uses the reference compass reads the file as pm-localize
// does: readConfig, evaluation::readReferenceCompass, rejectUnknown).
LocalizeConfig loadLocalizeConfig(const std::string& path);

}  // namespace pm::config
