#pragma once
// What a pm-localize run reports: one struct, written twice, for people (the terminal)
// and for scripts (--summary, an INI file).

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pm/common/pose.hpp"
#include "pm/evaluation/evaluate.hpp"
#include "pm/evaluation/relations.hpp"
#include "pm/global/types.hpp"

namespace pm::localize_tool {

struct RunSummary {
  // [run]
  std::string log, map, log_format;
  std::size_t steps = 0, scans = 0, prediction_only = 0, initialising = 0, lost = 0;
  std::size_t poses = 0;  // steps with a pose written
  // Steps whose odometry was doubted / replaced by the match from the last corrected
  // pose (docs/odometry-faults.md).
  std::size_t odometry_doubted = 0, odometry_distrusted = 0;
  int restarts = 0;
  // The background search ([background]): its starts, the scans it ran on, its kidnaps.
  int background_searches = 0;
  long background_scans = 0;
  int kidnaps = 0;
  long start_scan = 0;
  bool has_odometry = true;
  std::size_t backwards = 0;  // scans stamped earlier than a line above them (replayed in file order)
  double max_backwards_s = 0.0;       // by how much at most
  double max_time_backwards_s = 0.0;  // [log] max_time_backwards_s: beyond it, an error
  std::string log_error;      // non-empty when the log broke off
  std::optional<Pose2D> final_pose;
  // The compass line: shown with --global or after a LOST.
  bool show_compass = false;
  std::string compass;  // "none", "the log's" or "made from REF"
  // [global], with --global
  bool global = false;
  std::optional<global::GlobalDecision> decision;
  double decision_log_s = 0.0, decision_cpu_s = 0.0;
  std::vector<std::string> events;  // state changes, "t = ...: note"
  // [timing]
  double step_median_us = 0.0, step_p99_us = 0.0;
  // Where the run's wall time went (docs/performance.md "Whole process"): reading the map
  // (with its checksum); waiting for the log (loaded whole: the load; streamed: the time
  // the steps waited for the reader thread); the steps themselves (sum of step times);
  // from the start to the first step; the replay loop; committing the per-step files.
  double map_load_s = 0.0, log_wait_s = 0.0, steps_s = 0.0, to_first_step_s = 0.0;
  double loop_s = 0.0, commit_s = 0.0;
  bool log_streamed = false;
  // [accuracy], with a reference
  std::string reference;
  std::optional<evaluation::Comparison> accuracy;
  // [relations_file] / [relations_reference]
  struct Relations {
    std::string section;  // in the INI file
    std::string name;     // what the relations are
    evaluation::RelationStats stats;
  };
  std::vector<Relations> relations;
  // Where the outputs went (terminal only).
  std::string trajectory_file, steps_file, summary_file;
  std::vector<std::string> plots;
};

// The terminal text (pm-localize's stdout).
void writeSummaryText(std::ostream& os, const RunSummary& s);
// The --summary INI file's text: [run], [global], [timing], [accuracy], [relations_*].
std::string summaryIni(const RunSummary& s);

}  // namespace pm::localize_tool
