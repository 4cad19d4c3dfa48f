#pragma once
// pm-localize --report: the accuracy of a run against its reference as pictures.

#include <string>
#include <vector>

#include "pm/localize_tool/evaluate.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::localize_tool {

// Writes into `dir` (created with its parents when missing), each file atomically:
//   position_error.png  position error [m] against distance travelled [m] (paper Figs.
//                       16 / 24), mean and max in the title;
//   heading_error.png   heading error [deg] against distance travelled (Figs. 17 / 25);
//   trajectory.png      the map with the reference and the estimated trajectory over it.
// Estimates are drawn as compare() measured them: through the scan's mounting when the
// reference holds laser poses. Returns the paths written, in that order. A folder that
// cannot be created or written throws pm::io::InputError naming the path. With an empty
// reference (a run without one) only trajectory.png is written.
std::vector<std::string> writeTrackingReport(const std::string& dir,
                                             const pm::mapfile::MapData& map,
                                             const std::vector<EstimatedPose>& estimates,
                                             const Reference& reference,
                                             const Comparison& comparison);

}  // namespace pm::localize_tool
