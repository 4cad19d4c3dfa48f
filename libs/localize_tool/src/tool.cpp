#include "pm/localize_tool/tool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "pm/io/atomic_file.hpp"
#include "pm/io/error.hpp"
#include "pm/io/progress.hpp"
#include "pm/io/tum.hpp"
#include "pm/global/localizer.hpp"
#include "pm/localize_tool/compass.hpp"
#include "pm/localize_tool/config.hpp"
#include "pm/localize_tool/evaluate.hpp"
#include "pm/localize_tool/relations.hpp"
#include "pm/localize_tool/replay.hpp"
#include "pm/localize_tool/report.hpp"
#include "pm/mapfile/pmmap.hpp"

namespace pm::localize_tool {
namespace {

constexpr const char* kUsage =
    "usage: pm-localize --map MAP.pmmap --log LOG --out TRAJ.tum [options]\n"
    "\n"
    "Position Tracking (EKF + Perfect Match) over a recorded log, from --init or, with\n"
    "--global, from no start pose at all (Initial Position Computation); a robot whose\n"
    "match stays bad goes LOST and localises itself again.\n"
    "  --map FILE          map built by pm-map-build (.pmmap)\n"
    "  --log FILE          MRPT .rawlog, or CARMEN .clf/.log (optionally .gz/.bz2)\n"
    "  --out FILE          trajectory, TUM format: one line per laser scan processed\n"
    "                      (CARMEN: t is the scan's ipc timestamp)\n"
    "  --config FILE       INI file (configs/*.ini); unknown keys are errors\n"
    "  --init x,y,yaw_deg  start pose in the map frame (default 0,0,0)\n"
    "  --global            no start pose: global localisation by hypotheses (METHOD 4);\n"
    "                      the TUM file holds no pose while initialising\n"
    "  --compass SPEC      none | log (a rawlog's IMU yaw; the default when the log has\n"
    "                      one) | reference:REF (readings made from a reference with the\n"
    "                      [compass] noise, bias and bursts: a test aid)\n"
    "  --hypotheses FILE   per cycle and hypothesis: id, pose, cost, score, state\n"
    "  --start-scan N      begin at the N-th laser scan of the log (0-based)\n"
    "  --sensor LABEL      which laser of a rawlog with several\n"
    "  --steps FILE        per-step CSV: times, pose, sigmas, cost, points, inliers,\n"
    "                      iterations, match time, state (INITIALISING, TRACKING,\n"
    "                      PREDICT_ONLY, LOST)\n"
    "  --reference FILE    TUM file or SLAM-corrected CARMEN log: prints the errors\n"
    "                      and the relative error between consecutive reference poses\n"
    "  --relations FILE    Kuemmerle et al. 2009 relations file (t1 t2 x y z roll pitch\n"
    "                      yaw, t = the TUM t): relative translation / rotation error\n"
    "  --report DIR        PNG plots: the trajectories over the map, with --global the\n"
    "                      hypotheses at start and convergence and the survivors' cost\n"
    "                      and score at the decision, and with\n"
    "                      --reference, position and heading error against distance\n"
    "                      travelled (the paper's Figs. 16-17 / 24-25)\n"
    "  --summary FILE      the summary as an INI file ([run], [timing], [accuracy],\n"
    "                      [relations]) for scripts\n"
    "  --quiet             no progress bar\n"
    "  --help              this text\n"
    "exit codes: 0 done, 1 bad input (file, config, reference), 2 bad command line,\n"
    "3 partial: the log broke off; the outputs hold the steps before it and are valid\n";

struct Options {
  std::string map, log, out, config, steps, reference, sensor, summary, relations, report;
  std::string compass, hypotheses;
  bool global = false;
  Pose2D init;
  long start_scan = 0;
  bool quiet = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<double> parseNumbers(const std::string& s, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x)) {
      throw UsageError(what + ": '" + s + "' is not a comma-separated list of numbers");
    }
    v.push_back(x);
  }
  return v;
}

Options parse(int argc, const char* const* argv, bool* help) {
  Options o;
  *help = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      *help = true;
    } else if (a == "--map") {
      o.map = value();
    } else if (a == "--log") {
      o.log = value();
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--config") {
      o.config = value();
    } else if (a == "--steps") {
      o.steps = value();
    } else if (a == "--reference") {
      o.reference = value();
    } else if (a == "--global") {
      o.global = true;
    } else if (a == "--compass") {
      o.compass = value();
      try {
        parseCompassSpec(o.compass);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--compass: ") + e.what());
      }
    } else if (a == "--hypotheses") {
      o.hypotheses = value();
    } else if (a == "--relations") {
      o.relations = value();
    } else if (a == "--report") {
      o.report = value();
    } else if (a == "--summary") {
      o.summary = value();
    } else if (a == "--sensor") {
      o.sensor = value();
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--init") {
      const auto v = parseNumbers(value(), "--init");
      if (v.size() != 3) throw UsageError("--init takes x,y,yaw_deg");
      o.init = {v[0], v[1], deg2rad(v[2])};
    } else if (a == "--start-scan") {
      const auto v = parseNumbers(value(), "--start-scan");
      if (v.size() != 1 || v[0] < 0 || v[0] != std::floor(v[0])) {
        throw UsageError("--start-scan takes a scan index >= 0");
      }
      o.start_scan = static_cast<long>(v[0]);
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (*help) return o;
  if (o.map.empty()) throw UsageError("--map is required");
  if (o.log.empty()) throw UsageError("--log is required");
  if (o.out.empty()) throw UsageError("--out is required");

  return o;
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

// --reference that pairs with no step: say why instead of printing a table of zeros.
io::InputError unpairedReference(const std::string& path, const Reference& ref,
                                 const std::vector<EstimatedPose>& est) {
  double t0 = INFINITY, t1 = -INFINITY;
  for (const EstimatedPose& e : est) {
    const double t = ref.logger_time ? e.t_logger : e.t;
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  const bool any_scan_id = std::any_of(ref.poses.begin(), ref.poses.end(),
                                       [](const ReferencePose& r) { return r.scan_id != 0; });
  std::string why = "no reference pose could be paired with a step of the log: the " +
                    std::to_string(ref.poses.size()) + " reference poses span t = " +
                    fmt("%.3f", ref.poses.front().t) + " .. " + fmt("%.3f", ref.poses.back().t) +
                    " s, the " + std::to_string(est.size()) + " estimates t = " +
                    (est.empty() ? std::string("(none)")
                                 : fmt("%.3f", t0) + " .. " + fmt("%.3f", t1)) +
                    " s (" + (ref.logger_time ? "CARMEN logger time" : "TUM t") + ")";
  why += any_scan_id ? ", and no reference scan has the ranges of a log scan"
                     : " (a TUM reference has no scans to pair by content)";
  return io::InputError(path, "", why + "; is it the reference of this log?");
}

// The state column: the localiser's state, with a tracking step whose match was not used
// shown as PREDICT_ONLY.
std::string stateName(const global::LocalizerStep& st) {
  if (st.state == global::LocalizerState::kTracking && st.tracking &&
      st.tracking->step_state != localize::StepState::kTracking) {
    return "PREDICT_ONLY";
  }
  return global::toString(st.state);
}

std::string csvText(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

// What the replay loop gathers for the summary and the report.
struct RunRecord {
  std::vector<EstimatedPose> estimates;  // steps with a pose
  std::vector<double> step_us;
  std::size_t steps = 0, predict_only = 0, initialising = 0, lost = 0;
  std::size_t odometry_doubted = 0, odometry_distrusted = 0;  // docs/odometry-faults.md
  double first_t = 0.0;
  // The first decision of global localisation and what led to it.
  std::optional<global::GlobalDecision> decision;
  double decision_log_s = 0.0, decision_cpu_s = 0.0;
  std::vector<global::HypothesisSnapshot> at_start, at_convergence, at_decision;
  std::vector<std::string> events;  // state changes, in order

  void record(const global::LocalizerStep& st, const std::string& state, double t, double us) {
    ++steps;
    step_us.push_back(us);
    predict_only += state == "PREDICT_ONLY";
    initialising += state == "INITIALISING";
    lost += state == "LOST";
    if (st.tracking && st.tracking->odometry_fault != track::OdometryFault::kNone) {
      ++odometry_doubted;
      odometry_distrusted += st.tracking->odometry_distrusted;
    }
    if (!decision) decision_cpu_s += us * 1e-6;
    if (st.global && !decision) {
      const global::GlobalCycle& c = *st.global;
      if (c.restarted) {
        pending_start_ = c.hypotheses;
        pending_convergence_.clear();
      }
      if (c.converged && pending_convergence_.empty()) pending_convergence_ = c.hypotheses;
      if (c.decision) {
        decision = c.decision;
        decision_log_s = t - first_t;
        at_start = pending_start_;
        at_convergence = pending_convergence_;
        at_decision = c.hypotheses;
      }
    }
    if (!st.note.empty()) events.push_back(fmt("t = %.2f: ", t) + st.note);
  }

 private:
  std::vector<global::HypothesisSnapshot> pending_start_, pending_convergence_;
};

void writeStepRow(std::ostream& os, std::size_t step, std::size_t scan, const ReplayEvent& e,
                  const global::LocalizerStep& st, const std::string& state, double match_us) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%zu,%zu,%.6f,%.6f,", step, scan, e.t, e.t_logger);
  os << buf;
  if (st.pose_valid) {
    const Pose2D& p = st.estimate.pose;
    const Eigen::Matrix3d& P = st.estimate.covariance;
    std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.4f,%.6f,%.6f,%.4f,", p.x, p.y, rad2deg(p.theta),
                  std::sqrt(P(0, 0)), std::sqrt(P(1, 1)), rad2deg(std::sqrt(P(2, 2))));
    os << buf;
  } else {
    os << ",,,,,,";  // no pose while initialising (a wrong guess is worse than none)
  }
  std::string note = st.note;
  const auto add = [&note](const std::string& n) {
    if (!n.empty()) note += (note.empty() ? "" : "; ") + n;
  };
  if (st.tracking) {
    const match::MatchResult& m = st.tracking->match;
    std::snprintf(buf, sizeof buf, "%.6g,%zu,%.4f,%d,%.1f,", m.cost, m.points_used,
                  m.inlier_fraction, m.iterations, match_us);
    os << buf;
    add(st.tracking->note);
  } else if (st.global) {
    const global::GlobalCycle& c = *st.global;
    std::snprintf(buf, sizeof buf, ",%zu,,,%.1f,", c.points, match_us);
    os << buf;
    add("hypotheses " + std::to_string(c.live) + " (killed " + std::to_string(c.killed) +
        ", merged " + std::to_string(c.merged) + ")" + (c.converged ? ", converged" : "") +
        (c.with_compass ? "" : ", no compass"));
    if (note.find(c.note) == std::string::npos) add(c.note);
  } else {
    os << ",,,,,";
  }
  os << state << "," << csvText(note) << "\n";
}

void writeHypothesisRows(std::ostream& os, std::size_t step, std::size_t scan,
                         const global::GlobalCycle& c) {
  char buf[512];
  for (const global::HypothesisSnapshot& h : c.hypotheses) {
    std::string reason;
    if (h.state == global::HypothesisState::kKilled) reason = global::toString(h.reason);
    if (h.state == global::HypothesisState::kMerged) {
      reason = "into " + std::to_string(h.merged_into);
    }
    std::snprintf(buf, sizeof buf, "%zu,%zu,%.6f,%d,%s,%d,%u,%.4f,%.4f,%.2f,%.6g,%.4f,%d,%s,",
                  step, scan, c.t, c.attempt, global::toString(c.phase), c.with_compass ? 1 : 0,
                  h.id, h.pose.x, h.pose.y, rad2deg(h.pose.theta), h.cost, h.inlier_fraction,
                  h.score, global::toString(h.state));
    os << buf << reason << "\n";
  }
}

int run(const Options& o, std::ostream& out, std::ostream& err, bool bar_allowed) {
  LocalizeConfig cfg;
  if (!o.config.empty()) cfg = loadLocalizeConfig(o.config);
  if (!o.sensor.empty()) cfg.replay.sensor_label = o.sensor;

  const mapfile::MapData map = mapfile::readPmMap(o.map);
  // The field is capped at d_max; METHOD §1 needs d_max >= Lc for the cost to be right.
  if (map.field.dMax() + 1e-6 < cfg.localizer.match.lc_m) {
    throw io::InputError(o.config.empty() ? o.map : o.config, "[match] lc_m",
                         "Lc = " + fmt("%g", cfg.localizer.match.lc_m) +
                             " m exceeds the map's d_max = " + fmt("%g", map.field.dMax()) +
                             " m (" + o.map + "); rebuild the map with --d-max >= Lc");
  }
  field::Sample probe;
  if (!o.global && !map.field.sampleAtWorld(o.init.x, o.init.y, &probe)) {
    const auto& g = map.field.geometry();
    throw io::InputError(
        o.map, "", "initial pose (" + fmt("%g", o.init.x) + ", " + fmt("%g", o.init.y) +
                       ") is outside the map, which covers x in [" + fmt("%g", g.origin_x) +
                       ", " + fmt("%g", g.origin_x + g.width * g.resolution) + "], y in [" +
                       fmt("%g", g.origin_y) + ", " +
                       fmt("%g", g.origin_y + g.height * g.resolution) + "]");
  }

  // Compass: from the log (rawlog IMU yaw), made from a reference (a test aid), or none.
  // Without --compass a log's own compass is used when it has one.
  const CompassSpec compass = parseCompassSpec(o.compass.empty() ? "log" : o.compass);
  ReplayLog log = loadReplayLog(o.log, cfg.replay,
                                {compass.kind == CompassSpec::Kind::kLog, cfg.replay.compass_label});
  if (compass.kind == CompassSpec::Kind::kReference) {
    insertCompassEvents(log, referenceCompass(log, loadReference(compass.reference), cfg.compass));
  }
  if (!o.compass.empty() && compass.kind == CompassSpec::Kind::kLog && !log.has_compass) {
    throw io::InputError(o.log, "", "--compass log: the log holds no compass reading");
  }
  const bool use_compass = log.has_compass && compass.kind != CompassSpec::Kind::kNone;
  const std::size_t total_scans = static_cast<std::size_t>(
      std::count_if(log.events.begin(), log.events.end(),
                    [](const ReplayEvent& e) { return e.type == ReplayEvent::Type::kScan; }));

  global::Localizer localizer(map.field, map.occupancy, {cfg.localizer, cfg.global, cfg.lost});
  io::AtomicFile traj(o.out);
  std::unique_ptr<io::AtomicFile> steps, hyps;
  if (!o.steps.empty()) {
    steps = std::make_unique<io::AtomicFile>(o.steps);
    steps->stream() << "step,scan,t,t_logger,x,y,theta_deg,sigma_x_m,sigma_y_m,sigma_theta_deg,"
                       "cost,points,inlier_fraction,iterations,match_us,state,note\n";
  }
  if (!o.hypotheses.empty()) {
    hyps = std::make_unique<io::AtomicFile>(o.hypotheses);
    hyps->stream() << "step,scan,t,attempt,phase,with_compass,id,x,y,theta_deg,cost,"
                      "inlier_fraction,score,state,reason\n";
  }
  traj.stream() << "# pm-localize: t x y z qx qy qz qw (map frame); log " << o.log << "\n";

  io::ProgressBar bar("pm-localize", total_scans, bar_allowed && !o.quiet);
  RunRecord rec;
  std::size_t scan_index = 0;
  std::optional<Pose2D> odometry_before_start;
  bool started = false;
  for (const ReplayEvent& e : log.events) {
    const bool before_start = static_cast<long>(scan_index) < o.start_scan;
    if (e.type == ReplayEvent::Type::kOdometry) {
      // Before the start scan odometry only sets the reference for the first increment.
      if (before_start) {
        odometry_before_start = e.odometry;
      } else {
        localizer.addOdometry(e.t, e.odometry);
      }
      continue;
    }
    if (e.type == ReplayEvent::Type::kCompass) {
      if (use_compass && !before_start) localizer.addCompass(e.t, e.compass_heading_rad);
      continue;
    }
    const std::size_t this_scan = scan_index++;
    if (before_start) continue;
    if (!started) {
      started = true;
      if (odometry_before_start) localizer.addOdometry(e.t, *odometry_before_start);
      if (o.global) {
        try {
          localizer.startGlobal({}, use_compass);
        } catch (const std::invalid_argument& bad) {
          throw io::InputError(o.map, "", bad.what());  // e.g. a map with no free cell
        }
      } else {
        localizer.startTracking(o.init, use_compass);
      }
      rec.first_t = e.t;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const PointCloud pts = sensors::laserScanToPoints(e.scan, cfg.laser);
    const auto t1 = std::chrono::steady_clock::now();
    global::LocalizerStep st = localizer.addScan(e.t, pts);
    const auto t2 = std::chrono::steady_clock::now();
    const double match_us = std::chrono::duration<double, std::micro>(t2 - t1).count();
    const double step_us = std::chrono::duration<double, std::micro>(t2 - t0).count();
    const std::string state = stateName(st);
    rec.record(st, state, e.t, step_us);
    if (st.pose_valid) {
      const Pose2D& p = st.estimate.pose;
      rec.estimates.push_back(
          {e.t, e.t_logger, p, sensors::planarMount(e.scan), scanFingerprint(e.scan.ranges),
           st.estimate.covariance});
      traj.stream() << io::formatTumLine({e.t, p}) << "\n";
    }
    if (steps) writeStepRow(steps->stream(), rec.steps - 1, this_scan, e, st, state, match_us);
    if (hyps && st.global) writeHypothesisRows(hyps->stream(), rec.steps - 1, this_scan, *st.global);
    bar.update(scan_index);
  }
  bar.finish();
  traj.commit();
  if (steps) steps->commit();
  if (hyps) hyps->commit();
  const std::vector<EstimatedPose>& estimates = rec.estimates;
  const std::vector<double>& step_us = rec.step_us;
  const std::size_t predict_only = rec.predict_only;

  std::optional<Reference> ref;
  std::optional<Comparison> cmp;
  if (!o.reference.empty()) {
    ref = loadReference(o.reference);
    cmp = compare(estimates, *ref);
    if (cmp->position.n == 0) throw unpairedReference(o.reference, *ref, estimates);
  }
  // Relative errors (Kuemmerle et al. 2009): from a relations file, whose t is the TUM t
  // and whose motions are the laser's for CARMEN logs (the Freiburg files come from the
  // corrected logs); and always between consecutive reference poses when there is one.
  struct NamedRelations {
    std::string section;  // in the summary file
    std::string name;
    RelationStats stats;
  };
  std::vector<NamedRelations> rel;
  if (!o.relations.empty()) {
    rel.push_back({"relations_file", o.relations, evaluateRelations(estimates, readRelations(o.relations), false,
                                                  log.format == "CARMEN")});
  }
  if (ref) {
    rel.push_back({"relations_reference", "consecutive reference poses",
                   evaluateRelations(estimates, relationsFromReference(*ref), ref->logger_time,
                                     ref->laser_poses)});
  }
  std::vector<std::string> plots;
  if (!o.report.empty()) {
    plots = writeTrackingReport(o.report, map, estimates, ref ? *ref : Reference{},
                                cmp ? *cmp : Comparison{});
    if (rec.decision) {
      for (const std::string& p :
           writeGlobalReport(o.report, map, rec.at_start, rec.at_convergence, rec.at_decision,
                             rec.decision->hypothesis_id)) {
        plots.push_back(p);
      }
    }
  }

  out << "pm-localize: " << rec.steps << " steps (" << log.format << " " << o.log
      << ", " << total_scans << " scans";
  if (o.start_scan > 0) out << ", from scan " << o.start_scan;
  out << "), " << predict_only << " prediction-only";
  if (estimates.size() != rec.steps) out << ", " << estimates.size() << " poses written";
  if (!log.has_odometry) out << ", no odometry in the log (matcher alone)";
  if (log.backwards) out << ", " << log.backwards << " scans stamped before a record above them (kept in file order)";
  out << "\n";
  if (o.global || rec.lost > 0) {
    out << "  compass: " << (use_compass ? (compass.kind == CompassSpec::Kind::kReference
                                                ? "made from " + compass.reference
                                                : std::string("the log's"))
                                         : std::string("none")) << "\n";
  }
  if (o.global) {
    if (rec.decision) {
      const global::GlobalDecision& d = *rec.decision;
      out << "  global localisation: decided after " << fmt("%.1f", rec.decision_log_s)
          << " s of log and " << fmt("%.3f", rec.decision_cpu_s) << " s of CPU, at "
          << fmt("%.3f", d.pose.x) << " " << fmt("%.3f", d.pose.y) << " "
          << fmt("%.2f", rad2deg(d.pose.theta)) << " deg (hypothesis " << d.hypothesis_id
          << " of " << d.survivors << " survivors, score " << d.score << ")\n";
    } else {
      out << "  global localisation: no decision in " << rec.steps
          << " steps (no pose was written)\n";
    }
  }
  if (rec.lost > 0 || localizer.restarts() > 0) {
    out << "  lost " << rec.lost << " times, global localisation restarted "
        << localizer.restarts() << " times\n";
  }
  for (const std::string& ev : rec.events) out << "    " << ev << "\n";
  out << "  time per step: median " << fmt("%.1f", quantile(step_us, 0.5)) << " us, p99 "
      << fmt("%.1f", quantile(step_us, 0.99)) << " us\n";
  if (!estimates.empty()) {
    const Pose2D& f = estimates.back().pose;
    out << "  final pose: " << fmt("%.3f", f.x) << " " << fmt("%.3f", f.y) << " "
        << fmt("%.2f", rad2deg(f.theta)) << " deg\n";
  }
  if (cmp) {
    const Comparison& c = *cmp;
    out << "  accuracy vs " << o.reference << " (" << c.position.n << " poses matched, "
        << c.unmatched << " unmatched):\n"
        << "    position error [m]: mean " << fmt("%.4f", c.position.mean) << ", median "
        << fmt("%.4f", c.position.median) << ", rmse " << fmt("%.4f", c.position.rmse)
        << ", p90 " << fmt("%.4f", c.position.p90) << ", max " << fmt("%.4f", c.position.max)
        << "\n"
        << "    heading error [deg]: mean " << fmt("%.3f", c.heading.mean) << ", median "
        << fmt("%.3f", c.heading.median) << ", p90 " << fmt("%.3f", c.heading.p90)
        << ", max " << fmt("%.3f", c.heading.max) << "\n";
  }
  for (const NamedRelations& r : rel) {
    const RelationStats& st = r.stats;
    out << "  relative error vs " << r.name << " (" << st.n << " relations, " << st.unmatched
        << " unmatched): translation " << fmt("%.4f", st.trans_mean_m) << " +- "
        << fmt("%.4f", st.trans_std_m) << " m, rotation " << fmt("%.3f", st.rot_mean_deg)
        << " +- " << fmt("%.3f", st.rot_std_deg) << " deg\n";
  }
  if (!o.summary.empty()) {
    std::ostringstream ini;
    ini.precision(10);
    ini << "# pm-localize summary\n[run]\nlog = " << o.log << "\nmap = " << o.map
        << "\nsteps = " << rec.steps << "\nscans = " << total_scans
        << "\nprediction_only = " << predict_only
        << "\nlog_complete = " << (log.error.empty() ? "true" : "false") << "\n";
    if (!estimates.empty()) {
      const Pose2D& f = estimates.back().pose;
      ini << "final_x_m = " << f.x << "\nfinal_y_m = " << f.y
          << "\nfinal_theta_deg = " << rad2deg(f.theta) << "\n";
    }
    ini << "initialising = " << rec.initialising << "\nlost = " << rec.lost
        << "\nrestarts = " << localizer.restarts() << "\nposes = " << estimates.size()
        << "\nodometry_doubted = " << rec.odometry_doubted
        << "\nodometry_distrusted = " << rec.odometry_distrusted << "\n";
    if (o.global) {
      ini << "\n[global]\ndecided = " << (rec.decision ? "true" : "false") << "\n";
      if (rec.decision) {
        const global::GlobalDecision& d = *rec.decision;
        ini << "decision_log_s = " << rec.decision_log_s
            << "\ndecision_cpu_s = " << rec.decision_cpu_s << "\nx_m = " << d.pose.x
            << "\ny_m = " << d.pose.y << "\ntheta_deg = " << rad2deg(d.pose.theta)
            << "\nhypothesis = " << d.hypothesis_id << "\nsurvivors = " << d.survivors << "\n";
      }
    }
    ini << "\n[timing]\nstep_median_us = " << quantile(step_us, 0.5)
        << "\nstep_p99_us = " << quantile(step_us, 0.99) << "\n";
    if (cmp) {
      const Comparison& c = *cmp;
      ini << "\n[accuracy]\nreference = " << o.reference << "\nmatched = " << c.position.n
          << "\nunmatched = " << c.unmatched << "\nposition_mean_m = " << c.position.mean
          << "\nposition_median_m = " << c.position.median
          << "\nposition_rmse_m = " << c.position.rmse << "\nposition_p90_m = " << c.position.p90
          << "\nposition_max_m = " << c.position.max << "\nheading_mean_deg = " << c.heading.mean
          << "\nheading_median_deg = " << c.heading.median
          << "\nheading_p90_deg = " << c.heading.p90 << "\nheading_max_deg = " << c.heading.max
          << "\nby_scan_content = " << c.by_scan_content << "\nnees_mean = " << c.nees.mean
          << "\nnees_median = " << c.nees.median << "\nnees_p90 = " << c.nees.p90 << "\n";
    }
    for (const NamedRelations& r : rel) {
      const RelationStats& st = r.stats;
      ini << "\n[" << r.section << "]\nsource = " << r.name << "\nmatched = " << st.n
          << "\nunmatched = " << st.unmatched << "\ntranslation_mean_m = " << st.trans_mean_m
          << "\ntranslation_std_m = " << st.trans_std_m
          << "\nrotation_mean_deg = " << st.rot_mean_deg
          << "\nrotation_std_deg = " << st.rot_std_deg
          << "\ntranslation_sq_mean_m2 = " << st.trans_sq_mean_m2
          << "\nrotation_sq_mean_deg2 = " << st.rot_sq_mean_deg2 << "\n";
    }
    io::writeFileAtomically(o.summary, ini.str());
  }
  out << "  trajectory: " << o.out << "\n";
  if (steps) out << "  steps: " << o.steps << "\n";
  if (!o.summary.empty()) out << "  summary: " << o.summary << "\n";
  for (const std::string& p : plots) out << "  plot: " << p << "\n";
  if (!log.error.empty()) {
    err << "pm-localize: the log broke off: " << log.error << "\n"
        << "pm-localize: the outputs hold the " << estimates.size()
        << " steps before it and are complete up to there (exit code " << kExitPartial
        << ": partial)\n";
    return kExitPartial;
  }
  return kExitOk;
}

}  // namespace

int runLocalizeTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  bool help = false;
  Options o;
  try {
    o = parse(argc, argv, &help);
  } catch (const UsageError& e) {
    err << "pm-localize: " << e.what() << "\n\n" << kUsage;
    return kExitUsage;
  }
  if (help) {
    out << kUsage;
    return 0;
  }
  try {
    return run(o, out, err, &err == &std::cerr && io::stderrIsTerminal());
  } catch (const std::exception& e) {
    err << "pm-localize: error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

int runLocalizeTool(int argc, const char* const* argv) {
  return runLocalizeTool(argc, argv, std::cout, std::cerr);
}

}  // namespace pm::localize_tool
