#pragma once
// Compass sources for global localisation (METHOD §4). A log may carry a compass (an MRPT
// rawlog's CObservationIMU with a yaw, see ReplayCompassOptions); for logs that have none
// (the Radish CARMEN logs), the reference compass makes readings from a reference
// trajectory with configurable noise, bias and bursts of disturbance (steel beams, power
// lines). The reference compass is a TEST AID: it knows the answer, so it is never a
// substitute for a real sensor, only a controlled one. docs/global-localisation.md.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/localize_tool/evaluate.hpp"
#include "pm/localize_tool/replay.hpp"

namespace pm::localize_tool {

struct CompassReading {
  double t = 0.0;  // the log's output clock (ReplayEvent::t)
  double heading_rad = 0.0;
  // The scan (0-based among the log's scans) the reading was made for; npos for a
  // reading taken from the log itself.
  std::size_t scan_index = std::numeric_limits<std::size_t>::max();
};

// CompassBurst and ReferenceCompassParams ([compass] section) are in config.hpp.

// One reading per scan of the log: the reference heading of the vehicle at the scan's
// time, plus bias, N(0, sigma) and any burst active then. A sparse reference (the Intel
// corrected log has a keyframe every ~3 s) is carried from its nearest pose to the scan
// by the log's odometry heading; without odometry the nearest pose is used as it is.
// Laser-pose references (corrected CARMEN logs) are turned into vehicle headings through
// each scan's mounting. Throws std::invalid_argument for sigma < 0.
std::vector<CompassReading> referenceCompass(const ReplayLog& log, const Reference& reference,
                                             const ReferenceCompassParams& params);

// The log's own compass events (kCompass), in file order.
std::vector<CompassReading> logCompass(const ReplayLog& log);

// Puts readings made by referenceCompass into the log as kCompass events, each just before
// the scan it was made for; has_compass is set when any was inserted.
void insertCompassEvents(ReplayLog& log, const std::vector<CompassReading>& readings);

// The command line's --compass none | log | reference:REF (REF a TUM file or a corrected
// CARMEN log). Throws std::invalid_argument with what was expected.
struct CompassSpec {
  enum class Kind { kNone, kLog, kReference };
  Kind kind = Kind::kNone;
  std::string reference;  // kReference: the path after "reference:"
};
CompassSpec parseCompassSpec(const std::string& text);

}  // namespace pm::localize_tool
