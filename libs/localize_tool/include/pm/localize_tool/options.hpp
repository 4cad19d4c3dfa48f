#pragma once
// pm-localize's command line: the options and the --compass spec.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "pm/cli/command_line.hpp"
#include "pm/common/pose.hpp"

namespace pm::localize_tool {

// The command line's --compass none | log | reference:REF (REF a TUM file or a corrected
// CARMEN log). parseCompassSpec throws std::invalid_argument with what was expected.
struct CompassSpec {
  enum class Kind { kNone, kLog, kReference };
  Kind kind = Kind::kNone;
  std::string reference;  // kReference: the path after "reference:"
};
CompassSpec parseCompassSpec(const std::string& text);

struct Options {
  std::string map, log, out, config, steps, reference, sensor, summary, relations, report;
  std::string scan_topic, odom_topic, odom_frame, base_frame;  // ROS bags
  bool list_topics = false;
  std::string compass, hypotheses, lut;
  bool global = false;
  // --init: a pose, or a TUM file whose first pose is the start (init_file); exactly one
  // of them or --global.
  std::optional<Pose2D> init;
  std::string init_file;
  // --site-map NAME=FILE: the maps a session rawlog's SWITCH_MAP commands name (by pm-robot's
  // [maps] name, or a recorded path to read from another file).
  std::map<std::string, std::string> site_maps;
  long start_scan = 0;
  bool quiet = false;
  bool help = false;
  bool whole_log = false;  // read the whole log before the first step (no streaming)
};

// A command line that cannot be run: exit code 2 with the usage.
using UsageError = cli::UsageError;

extern const char* const kUsage;

// Through the shared pm::cli parser; throws UsageError naming the option. With --help the
// rest is not checked.
Options parseOptions(int argc, const char* const* argv);

}  // namespace pm::localize_tool
