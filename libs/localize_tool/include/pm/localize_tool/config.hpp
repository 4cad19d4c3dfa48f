#pragma once
// The pm-localize INI file: one section per stage, keys named as the params-struct
// fields (CONVENTIONS §3-4). Unknown keys and sections are errors.

#include <string>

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
};

struct LocalizeConfig {
  localize::LocalizerParams localizer;
  sensors::LaserToPointsParams laser;
  ReplayParams replay;
};

// Sections: [log], [laser], [tracking], [odometry], [match], [rprop].
void readConfig(io::ConfigReader& reader, LocalizeConfig& config);
LocalizeConfig loadLocalizeConfig(const std::string& path);

}  // namespace pm::localize_tool
