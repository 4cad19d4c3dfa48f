#pragma once
// The localiser's INI file -> every stage's params struct, for pm-localize and the
// on-robot program: one section per stage, keys named as the params-struct fields
// (CONVENTIONS §3-4), validated when read. Unknown keys and sections are errors.

#include <optional>
#include <string>

#include "pm/evaluation/reference_compass.hpp"
#include "pm/io/ini.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/replay/replay.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/tilting_laser.hpp"
#include "pm/vision/params.hpp"

namespace pm::config {

struct LocalizeConfig {
  // [tracking], [odometry], [match], [rprop], [global], [lost]
  localize::LocalizerParams localizer;
  sensors::LaserToPointsParams laser;  // [laser]
  // [tilting_laser]: when the section is present, scans go through the tilting laser's
  // 3D stage (its mount, sweep and z_min) instead of [laser] (docs/robvigil.md).
  std::optional<sensors::TiltingLaserParams> tilting;
  replay::ReplayParams replay;         // [log]
  // [compass]: the reference compass of --compass reference:REF, a test aid.
  evaluation::ReferenceCompassParams compass;
  // [lut], [mirror], [scan]: an MSL camera (docs/msl.md). Present when the file has a
  // [mirror] section; the log's camera images are then replayed (replay.read_images).
  std::optional<vision::VisionParams> vision;
};

// Sections: [log], [laser], [tilting_laser], [tracking], [odometry], [match], [rprop],
// [global], [lost], [compass], and for an MSL camera [lut], [mirror], [scan].
void readConfig(io::ConfigReader& reader, LocalizeConfig& config);
LocalizeConfig loadLocalizeConfig(const std::string& path);

}  // namespace pm::config
