#include "pm/localize_tool/summary.hpp"
#include "pm/io/text.hpp"

#include <cstdio>
#include <sstream>

namespace pm::localize_tool {
namespace {

std::string fmt(const char* f, double a) { return io::formatNumber(f, a); }

}  // namespace

void writeSummaryText(std::ostream& out, const RunSummary& s) {
  out << "pm-localize: " << s.steps << " steps (" << s.log_format << " " << s.log << ", "
      << s.scans << " scans";
  if (s.start_scan > 0) out << ", from scan " << s.start_scan;
  out << "), " << s.prediction_only << " prediction-only";
  if (s.poses != s.steps) out << ", " << s.poses << " poses written";
  if (!s.has_odometry) out << ", no odometry in the log (matcher alone)";
  out << "\n";
  // Said as what it is: the clock jitter of a log such as Intel's (1612 scans up to 0.9 s
  // early), not a fault; the run uses every such scan.
  if (s.backwards) {
    out << "  " << s.backwards << (s.backwards == 1 ? " scan is" : " scans are") << " stamped up to " << fmt("%.2f", s.max_backwards_s)
        << " s earlier than a line above them (the log's clock jitter, within "
        << "max_time_backwards_s = " << fmt("%g", s.max_time_backwards_s)
        << " s); they are replayed in file order\n";
  }
  if (s.show_compass) out << "  compass: " << s.compass << "\n";
  if (s.global) {
    if (s.decision) {
      const global::GlobalDecision& d = *s.decision;
      out << "  global localisation: decided after " << fmt("%.1f", s.decision_log_s)
          << " s of log and " << fmt("%.3f", s.decision_cpu_s) << " s of CPU, at "
          << fmt("%.3f", d.pose.x) << " " << fmt("%.3f", d.pose.y) << " "
          << fmt("%.2f", rad2deg(d.pose.theta)) << " deg (hypothesis " << d.hypothesis_id
          << " of " << d.survivors << " survivors, score " << d.score << ")\n";
    } else {
      out << "  global localisation: no decision in " << s.steps
          << " steps (no pose was written)\n";
    }
  }
  if (s.lost > 0 || s.restarts > 0) {
    out << "  lost " << s.lost << " times, global localisation restarted " << s.restarts
        << " times\n";
  }
  for (const std::string& ev : s.events) out << "    " << ev << "\n";
  if (s.background_searches > 0) {
    out << "  background search: " << s.background_searches << " times, on "
        << s.background_scans << " of " << s.steps << " steps, " << s.kidnaps << " kidnaps\n";
  }
  out << "  time per step: median " << fmt("%.1f", s.step_median_us) << " us, p99 "
      << fmt("%.1f", s.step_p99_us) << " us\n";
  if (s.final_pose) {
    const Pose2D& f = *s.final_pose;
    out << "  final pose: " << fmt("%.3f", f.x) << " " << fmt("%.3f", f.y) << " "
        << fmt("%.2f", rad2deg(f.theta)) << " deg\n";
  }
  if (s.accuracy) {
    const evaluation::Comparison& c = *s.accuracy;
    out << "  accuracy vs " << s.reference << " (" << c.position.n << " poses matched, "
        << c.unmatched << " unmatched):\n"
        << evaluation::accuracyLines(c, "    ");
  }
  for (const RunSummary::Relations& r : s.relations) {
    const evaluation::RelationStats& st = r.stats;
    out << "  relative error vs " << r.name << " (" << st.n << " relations, " << st.unmatched
        << " unmatched): translation " << fmt("%.4f", st.trans_mean_m) << " +- "
        << fmt("%.4f", st.trans_std_m) << " m, rotation " << fmt("%.3f", st.rot_mean_deg)
        << " +- " << fmt("%.3f", st.rot_std_deg) << " deg\n";
  }
  out << "  trajectory: " << s.trajectory_file << "\n";
  if (!s.steps_file.empty()) out << "  steps: " << s.steps_file << "\n";
  if (!s.summary_file.empty()) out << "  summary: " << s.summary_file << "\n";
  for (const std::string& p : s.plots) out << "  plot: " << p << "\n";
}

std::string summaryIni(const RunSummary& s) {
  std::ostringstream ini;
  ini.precision(10);
  ini << "# pm-localize summary\n[run]\nlog = " << s.log << "\nmap = " << s.map
      << "\nsteps = " << s.steps << "\nscans = " << s.scans
      << "\nprediction_only = " << s.prediction_only
      << "\nlog_complete = " << (s.log_error.empty() ? "true" : "false") << "\n";
  if (s.final_pose) {
    const Pose2D& f = *s.final_pose;
    ini << "final_x_m = " << f.x << "\nfinal_y_m = " << f.y
        << "\nfinal_theta_deg = " << rad2deg(f.theta) << "\n";
  }
  ini << "initialising = " << s.initialising << "\nlost = " << s.lost
      << "\nrestarts = " << s.restarts << "\nbackground_searches = " << s.background_searches
      << "\nbackground_scans = " << s.background_scans << "\nkidnaps = " << s.kidnaps
      << "\nposes = " << s.poses
      << "\nodometry_doubted = " << s.odometry_doubted
      << "\nodometry_distrusted = " << s.odometry_distrusted << "\n";
  if (s.global) {
    ini << "\n[global]\ndecided = " << (s.decision ? "true" : "false") << "\n";
    if (s.decision) {
      const global::GlobalDecision& d = *s.decision;
      ini << "decision_log_s = " << s.decision_log_s << "\ndecision_cpu_s = " << s.decision_cpu_s
          << "\nx_m = " << d.pose.x << "\ny_m = " << d.pose.y
          << "\ntheta_deg = " << rad2deg(d.pose.theta) << "\nhypothesis = " << d.hypothesis_id
          << "\nsurvivors = " << d.survivors << "\n";
    }
  }
  ini << "\n[timing]\nstep_median_us = " << s.step_median_us
      << "\nstep_p99_us = " << s.step_p99_us << "\nlog_streamed = "
      << (s.log_streamed ? "true" : "false") << "\nmap_load_s = " << s.map_load_s
      << "\nlog_wait_s = " << s.log_wait_s << "\nto_first_step_s = " << s.to_first_step_s
      << "\nsteps_s = " << s.steps_s << "\nloop_s = " << s.loop_s
      << "\ncommit_s = " << s.commit_s << "\n";
  if (s.accuracy) {
    ini << "\n" << evaluation::accuracyIniSection(s.reference, *s.accuracy);
  }
  for (const RunSummary::Relations& r : s.relations) {
    const evaluation::RelationStats& st = r.stats;
    ini << "\n[" << r.section << "]\nsource = " << r.name << "\nmatched = " << st.n
        << "\nunmatched = " << st.unmatched << "\ntranslation_mean_m = " << st.trans_mean_m
        << "\ntranslation_std_m = " << st.trans_std_m
        << "\nrotation_mean_deg = " << st.rot_mean_deg
        << "\nrotation_std_deg = " << st.rot_std_deg
        << "\ntranslation_sq_mean_m2 = " << st.trans_sq_mean_m2
        << "\nrotation_sq_mean_deg2 = " << st.rot_sq_mean_deg2 << "\n";
  }
  return ini.str();
}

}  // namespace pm::localize_tool
