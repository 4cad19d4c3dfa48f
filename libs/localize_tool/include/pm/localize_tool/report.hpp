#pragma once
// pm-localize --report: the accuracy of a run against its reference as pictures.

#include <cstdint>
#include <string>
#include <vector>

#include "pm/global/types.hpp"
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

// The global-localisation pictures of a run with --global (paper Figs. 10-13 / 18-21):
//   hypotheses_start.png      every hypothesis as laid, over the map;
//   hypotheses_converged.png  the survivors when the convergence rule first held;
//   decision_cost.png         cost of each survivor in the cycle of the decision, by id;
//   decision_score.png        its score (points of METHOD §4.2.5) in that cycle.
// `chosen` is the chosen hypothesis' id (drawn in another colour); empty snapshot lists
// leave their picture out. Returns the paths written.
std::vector<std::string> writeGlobalReport(
    const std::string& dir, const pm::mapfile::MapData& map,
    const std::vector<global::HypothesisSnapshot>& at_start,
    const std::vector<global::HypothesisSnapshot>& at_convergence,
    const std::vector<global::HypothesisSnapshot>& at_decision, std::uint32_t chosen);

}  // namespace pm::localize_tool
