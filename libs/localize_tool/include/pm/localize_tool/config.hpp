#pragma once
// The pm-localize INI file: one section per stage, keys named as the params-struct
// fields (CONVENTIONS §3-4). Unknown keys and sections are errors.

#include <cstdint>
#include <string>
#include <vector>

#include "pm/global/localizer.hpp"
#include "pm/io/ini.hpp"
#include "pm/localize/tracker.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::localize_tool {

// [log] section: how logs are replayed.
struct ReplayParams {
  std::string sensor_label;          // which laser of a rawlog (empty: the only one)
  double carmen_range_max_m = 81.0;  // FLASER/RLASER "no echo" threshold (no PARAM line)
  // Records stay in file order. A timestamp a little before the one above it (the Intel
  // log has hundreds, < 1 s) is jitter and accepted; a jump back by more than this is an
  // error naming the line.
  double max_time_backwards_s = 1.0;
  // Which compass of a rawlog (CObservationIMU with a yaw; empty: the only one).
  std::string compass_label;
};

// A disturbance of the reference compass: from start_s (seconds after the log's first scan) for duration_s, the
// reading is off by offset_rad more.
struct CompassBurst {
  double start_s = 0.0;
  double duration_s = 0.0;
  double offset_rad = 0.0;
};

// [compass] section: the reference compass of --compass reference:REF (a test aid,
// compass.hpp). In the file: sigma_deg, bias_deg, seed, max_gap_s and
// bursts = start_s:duration_s:offset_deg, ... (comma-separated).
struct ReferenceCompassParams {
  double sigma_rad = 0.0872664625997165;  // 5 degrees, white noise per reading
  double bias_rad = 0.0;                  // constant offset
  std::vector<CompassBurst> bursts;
  std::uint32_t seed = 1;  // fixed: the same log gives the same readings
  // A scan whose nearest reference pose is farther away in time gets no reading.
  double max_gap_s = 5.0;
};

struct LocalizeConfig {
  localize::LocalizerParams localizer;
  global::GlobalParams global;
  global::LostParams lost;
  ReferenceCompassParams compass;
  sensors::LaserToPointsParams laser;
  ReplayParams replay;
};

// Sections: [log], [laser], [tracking], [odometry], [match], [rprop], [global], [lost],
// [compass].
void readConfig(io::ConfigReader& reader, LocalizeConfig& config);
LocalizeConfig loadLocalizeConfig(const std::string& path);

}  // namespace pm::localize_tool
