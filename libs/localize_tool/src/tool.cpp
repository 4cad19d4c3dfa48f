#include "pm/localize_tool/tool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "inputs.hpp"
#include "pm/evaluation/evaluate.hpp"
#include "pm/evaluation/relations.hpp"
#include "pm/io/atomic_file.hpp"
#include "pm/command/datagram.hpp"
#include "pm/io/error.hpp"
#include "pm/io/progress.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/localize_tool/options.hpp"
#include "pm/localize_tool/summary.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/msl/symmetry.hpp"
#include "pm/replay/replay.hpp"
#include "pm/localize_tool/report.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/rosbag/rosbag.hpp"
#include "pm/io/text.hpp"

namespace pm::localize_tool {
namespace {

using replay::ReplayEvent;

std::string fmt(const char* f, double a) { return io::formatNumber(f, a); }

// The state column: the localiser's state, with a tracking step whose match was not used
// shown as PREDICT_ONLY.
std::string stateName(const localize::LocalizerStep& st) {
  if (st.state == localize::LocalizerState::kTracking && st.tracking &&
      st.tracking->step_state != track::StepState::kTracking) {
    return "PREDICT_ONLY";
  }
  return localize::toString(st.state);
}

std::string csvText(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

// What the replay loop gathers for the summary and the report.
struct RunRecord {
  std::vector<evaluation::EstimatedPose> estimates;  // steps with a pose
  std::vector<double> step_us;
  std::size_t steps = 0, predict_only = 0, initialising = 0, lost = 0;
  std::size_t odometry_doubted = 0, odometry_distrusted = 0;  // docs/odometry-faults.md
  double first_t = 0.0;
  // The first decision of global localisation and what led to it.
  std::optional<global::GlobalDecision> decision;
  double decision_log_s = 0.0, decision_cpu_s = 0.0;
  std::vector<global::HypothesisSnapshot> at_start, at_convergence, at_decision;
  std::vector<std::string> events;  // state changes, in order
  std::size_t symmetry_ambiguous = 0;  // MSL decisions without a compass its twin fits as well
  std::string symmetry_note;

  void record(const localize::LocalizerStep& st, const std::string& state, double t, double us) {
    ++steps;
    step_us.push_back(us);
    predict_only += state == "PREDICT_ONLY";
    initialising += state == "INITIALISING";
    lost += state == "LOST";
    if (st.tracking && st.tracking->odometry_doubted) {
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

void writeStepRow(std::ostream& os, std::size_t step, std::size_t scan, const replay::ReplayEvent& e,
                  const localize::LocalizerStep& st, const std::string& state, double match_us) {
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

// The per-step files, each written atomically: committed once the replay is over.
struct StepFiles {
  io::AtomicFile trajectory;
  std::unique_ptr<io::AtomicFile> steps, hypotheses;

  explicit StepFiles(const Options& o) : trajectory(o.out) {
    if (!o.steps.empty()) {
      steps = std::make_unique<io::AtomicFile>(o.steps);
      steps->stream() << "step,scan,t,t_logger,x,y,theta_deg,sigma_x_m,sigma_y_m,sigma_theta_deg,"
                         "cost,points,inlier_fraction,iterations,match_us,state,note\n";
    }
    if (!o.hypotheses.empty()) {
      hypotheses = std::make_unique<io::AtomicFile>(o.hypotheses);
      hypotheses->stream() << "step,scan,t,attempt,phase,with_compass,id,x,y,theta_deg,cost,"
                              "inlier_fraction,score,state,reason\n";
    }
    trajectory.stream() << "# pm-localize: t x y z qx qy qz qw (map frame); log " << o.log << "\n";
  }
  void commit() {
    trajectory.commit();
    if (steps) steps->commit();
    if (hypotheses) hypotheses->commit();
  }
};

// Step 2: every event of the log through the localiser, one at a time, from --start-scan.
// The localiser and its map are the replay's: a recorded SWITCH_MAP replaces both, as it
// did on the robot (RobotCore::switchMap).
class Replay {
 public:
  Replay(const Options& o, Inputs& in, StepFiles& files)
      : o_(o), in_(in), files_(files),
        localizer_(std::make_unique<localize::Localizer>(in.map.matchField(), in.map.occupancy,
                                                         in.cfg.localizer)) {}

  RunRecord run(bool bar_allowed);
  const localize::Localizer& localizer() const { return *localizer_; }
  // The map in use: the last SWITCH_MAP's, else the one --map named.
  const mapfile::MapData& map() const { return switched_map_ ? *switched_map_ : in_.map; }

 private:
  bool feed(const ReplayEvent& e, bool before_start);
  void applyCommand(const ReplayEvent& e);
  void switchMap(const ReplayEvent& e, const command::SwitchMap& sm);
  void start(const ReplayEvent& e);
  void step(const ReplayEvent& e, std::size_t this_scan);
  void noteSymmetry(localize::LocalizerStep& st, const PointCloud& pts);
  void write(const ReplayEvent& e, const localize::LocalizerStep& st, const std::string& state,
             std::size_t this_scan, double match_us);

  const Options& o_;
  Inputs& in_;
  StepFiles& files_;
  // The map a SWITCH_MAP loaded (in.map until then), kept at a fixed address because the
  // localiser holds its field by reference.
  std::unique_ptr<mapfile::MapData> switched_map_;
  std::unique_ptr<localize::Localizer> localizer_;
  RunRecord rec_;
  std::optional<Pose2D> odometry_before_start_;
  std::optional<std::pair<double, Pose2D>> last_odometry_;  // the next localiser's reference
  bool started_ = false;
};

RunRecord Replay::run(bool bar_allowed) {
  io::ProgressBar bar("pm-localize", in_.total_scans, bar_allowed && !o_.quiet);
  // A loaded log is handed out from here (in.log stays where it is from now on).
  if (!in_.source) in_.source = std::make_unique<replay::ReplayLogSource>(in_.log);
  std::size_t scan_index = 0;
  const Clock::time_point loop_t0 = Clock::now();
  for (;;) {
    const Clock::time_point wait_t0 = Clock::now();
    std::optional<ReplayEvent> next = in_.source->next();
    if (in_.streamed) in_.times.log_wait_s += secondsSince(wait_t0);
    if (!next) break;
    const bool before_start = static_cast<long>(scan_index) < o_.start_scan;
    if (!feed(*next, before_start)) continue;
    const std::size_t this_scan = scan_index++;
    if (before_start) continue;
    if (!started_) start(*next);
    step(*next, this_scan);
    bar.update(scan_index);
  }
  bar.finish();
  in_.times.loop_s = secondsSince(loop_t0);
  finishStream(o_, in_, scan_index);
  return std::move(rec_);
}

// Odometry and compass into the localiser; true for an event that is a step of the stage.
bool Replay::feed(const ReplayEvent& e, bool before_start) {
  if (e.type == ReplayEvent::Type::kOdometry) {
    // Before the start scan odometry only sets the reference for the first increment.
    if (before_start) {
      odometry_before_start_ = e.odometry;
    } else {
      localizer_->addOdometry(e.t, e.odometry);
      last_odometry_ = {e.t, e.odometry};
    }
    return false;
  }
  if (e.type == ReplayEvent::Type::kCompass) {
    if (in_.use_compass && !before_start) localizer_->addCompass(e.t, e.compass_heading_rad);
    return false;
  }
  if (e.type == ReplayEvent::Type::kCommand) {
    if (!before_start) applyCommand(e);
    return false;
  }
  // With a camera its frames are the steps, without one the laser scans.
  return in_.stage->isStep(e);
}

// A runtime command pm-robot accepted (its session rawlog, docs/robot.md): the Localizer
// told what pm-robot's RobotCore was told, at the same point of the log. A command before
// the first step replaces the start, as on the robot.
void Replay::applyCommand(const ReplayEvent& e) {
  const command::ParseResult r = command::parseBody(e.command);
  if (r.outcome != command::ParseOutcome::kOk) {
    throw io::InputError(o_.log, e.where, "a command that does not parse: " + r.why);
  }
  if (!started_) start(e);
  const command::Command& c = r.datagram.command;
  if (const auto* sp = std::get_if<command::SetPose>(&c)) {
    localizer_->startTracking(sp->pose.pose, sp->pose.covariance, in_.use_compass);
  } else if (const auto* rl = std::get_if<command::Relocalise>(&c)) {
    localizer_->startGlobal(rl->seed ? std::optional<Pose2D>(rl->seed->pose) : std::nullopt,
                            in_.use_compass);
  } else {
    switchMap(e, std::get<command::SwitchMap>(c));
  }
}

// The map the command named: by name through --site-map (pm-robot's [maps] is not in the
// log), by path as recorded unless --site-map redirects that path. The same checks against
// the config as the first map (and as pm-robot's switch); the next localiser starts from
// the last odometry, then tracks from the pose given or localises globally.
void Replay::switchMap(const ReplayEvent& e, const command::SwitchMap& sm) {
  const auto it = o_.site_maps.find(sm.map);
  if (sm.by == command::SwitchMap::By::kName && it == o_.site_maps.end()) {
    throw io::InputError(o_.log, e.where,
                         "SWITCH_MAP NAME " + sm.map + ": the session names a map of pm-robot's "
                         "[maps]; give pm-localize --site-map " + sm.map + "=FILE");
  }
  const std::string file = it != o_.site_maps.end() ? it->second : sm.map;
  auto next_map = std::make_unique<mapfile::MapData>(mapfile::readPmMap(file));
  sensor_stage::checkMap(in_.cfg, *next_map, {o_.config, file, o_.lut});
  auto next = std::make_unique<localize::Localizer>(next_map->matchField(), next_map->occupancy,
                                                    in_.cfg.localizer);
  if (last_odometry_) next->addOdometry(last_odometry_->first, last_odometry_->second);
  if (sm.pose) {
    next->startTracking(sm.pose->pose, sm.pose->covariance, in_.use_compass);
  } else {
    next->startGlobal({}, in_.use_compass);
  }
  localizer_ = std::move(next);  // the old localiser goes before its map
  switched_map_ = std::move(next_map);
  rec_.events.push_back(fmt("t = %.2f: ", e.t) + "map switched by command to " + file +
                        (sm.pose ? ", tracking from the pose given" : ", global localisation"));
}

void Replay::start(const ReplayEvent& e) {
  started_ = true;
  if (odometry_before_start_) {
    localizer_->addOdometry(e.t, *odometry_before_start_);
    last_odometry_ = {e.t, *odometry_before_start_};
  }
  if (!in_.init) {
    try {
      localizer_->startGlobal({}, in_.use_compass);
    } catch (const std::invalid_argument& bad) {
      throw io::InputError(o_.map, "", bad.what());  // e.g. a map with no free cell
    }
  } else {
    localizer_->startTracking(*in_.init, in_.use_compass);
  }
  rec_.first_t = e.t;
  in_.times.to_first_step_s = secondsSince(in_.times.start);
}

void Replay::step(const ReplayEvent& e, std::size_t this_scan) {
  const auto t0 = Clock::now();
  const PointCloud pts = sensor_stage::stepPoints(*in_.stage, e, o_.log);
  const auto t1 = Clock::now();
  localize::LocalizerStep st = localizer_->addScan(e.t, pts);
  noteSymmetry(st, pts);
  const auto t2 = Clock::now();
  const double match_us = std::chrono::duration<double, std::micro>(t2 - t1).count();
  const double step_us = std::chrono::duration<double, std::micro>(t2 - t0).count();
  const std::string state = stateName(st);
  rec_.record(st, state, e.t, step_us);
  in_.times.steps_s += step_us * 1e-6;
  write(e, st, state, this_scan, match_us);
}

// The MSL field's half-turn symmetry: a decision without the compass that its twin
// explains as well is reported, not taken silently (docs/msl.md).
void Replay::noteSymmetry(localize::LocalizerStep& st, const PointCloud& pts) {
  if (!in_.camera || !st.global || !st.global->decision || st.global->with_compass) return;
  const global::GlobalParams& g = in_.cfg.localizer.global;
  // The prior region first: when it tells the half, the twin's match is not needed.
  if (msl::regionTellsTheHalf(st.global->decision->start_pose, g)) return;
  const msl::SymmetryCheck sym = msl::checkSymmetry(
      map().field, pts, st.global->decision->pose, g.score_ratio, in_.cfg.localizer.tracking.match);
  if (!sym.ambiguous) return;
  ++rec_.symmetry_ambiguous;
  const std::string note = "field symmetry: the pose chosen without a compass fits as well turned "
                           "by 180 degrees (cost " + fmt("%.2e", sym.cost) + ", twin " +
                           fmt("%.2e", sym.twin_cost) + "); the half is not known, use the compass";
  st.note = st.note.empty() ? note : st.note + "; " + note;
  rec_.symmetry_note = note;
}

void Replay::write(const ReplayEvent& e, const localize::LocalizerStep& st,
                   const std::string& state, std::size_t this_scan, double match_us) {
  if (st.pose_valid) {
    const Pose2D& p = st.estimate.pose;
    rec_.estimates.push_back({e.t, e.t_logger, p, sensors::planarMount(e.scan),
                              evaluation::scanFingerprint(e.scan.ranges), st.estimate.covariance});
    files_.trajectory.stream() << io::formatTumLine({e.t, p}) << "\n";
  }
  const std::size_t step = rec_.steps - 1;
  if (files_.steps) writeStepRow(files_.steps->stream(), step, this_scan, e, st, state, match_us);
  if (files_.hypotheses && st.global) {
    writeHypothesisRows(files_.hypotheses->stream(), step, this_scan, *st.global);
  }
}

// Step 3: errors against the reference and the relative errors.
struct Evaluation {
  std::optional<evaluation::Reference> reference;
  std::optional<evaluation::Comparison> comparison;
  std::vector<RunSummary::Relations> relations;
};

// --reference that pairs with no step: say why instead of printing a table of zeros.
io::InputError unpairedReference(const std::string& path, const evaluation::Reference& ref,
                                 const std::vector<evaluation::EstimatedPose>& est) {
  double t0 = INFINITY, t1 = -INFINITY;
  for (const evaluation::EstimatedPose& e : est) {
    const double t = ref.logger_time ? e.t_logger : e.t;
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  const bool any_scan_id =
      std::any_of(ref.poses.begin(), ref.poses.end(),
                  [](const evaluation::ReferencePose& r) { return r.scan_id != 0; });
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

Evaluation evaluate(const Options& o, const Inputs& in, const RunRecord& rec) {
  Evaluation ev;
  if (in.reference) {
    ev.reference = in.reference;
    ev.comparison = evaluation::compare(rec.estimates, *ev.reference);
    if (ev.comparison->position.n == 0) {
      throw unpairedReference(o.reference, *ev.reference, rec.estimates);
    }
  }
  // Relative errors (Kuemmerle et al. 2009): from a relations file, whose t is the TUM t
  // and whose motions are the laser's for CARMEN logs (the Freiburg files come from the
  // corrected logs); and always between consecutive reference poses when there is one.
  if (in.relations) {
    ev.relations.push_back(
        {"relations_file", o.relations,
         evaluation::evaluateRelations(rec.estimates, *in.relations, false,
                                       in.log.format == "CARMEN")});
  }
  if (ev.reference) {
    const evaluation::Reference& ref = *ev.reference;
    ev.relations.push_back(
        {"relations_reference", "consecutive reference poses",
         evaluation::evaluateRelations(rec.estimates, evaluation::relationsFromReference(ref),
                                       ref.logger_time, ref.laser_poses)});
  }
  return ev;
}

RunSummary summarize(const Options& o, const Inputs& in, const RunRecord& rec,
                     const localize::Localizer& localizer, Evaluation ev) {
  RunSummary s;
  s.log = o.log;
  s.map = o.map;
  s.log_format = in.log.format;
  s.steps = rec.steps;
  s.scans = in.total_scans;
  s.prediction_only = rec.predict_only;
  s.initialising = rec.initialising;
  s.lost = rec.lost;
  s.poses = rec.estimates.size();
  s.odometry_doubted = rec.odometry_doubted;
  s.odometry_distrusted = rec.odometry_distrusted;
  s.restarts = localizer.restarts();
  s.background_searches = localizer.backgroundStarts();
  s.background_scans = localizer.backgroundCycles();
  s.kidnaps = localizer.kidnaps();
  s.start_scan = o.start_scan;
  s.has_odometry = in.log.has_odometry;
  s.backwards = in.log.backwards;
  s.max_backwards_s = in.log.max_backwards_s;
  s.max_time_backwards_s = in.cfg.replay.max_time_backwards_s;
  s.log_error = in.log.error;
  if (!rec.estimates.empty()) s.final_pose = rec.estimates.back().pose;
  s.show_compass = o.global || rec.lost > 0;
  s.compass = in.use_compass ? (in.compass.kind == CompassSpec::Kind::kReference
                                    ? "made from " + in.compass.reference
                                    : std::string("the log's"))
                             : std::string("none");
  s.global = o.global;
  s.decision = rec.decision;
  s.decision_log_s = rec.decision_log_s;
  s.decision_cpu_s = rec.decision_cpu_s;
  s.events = rec.events;
  s.step_median_us = evaluation::quantile(rec.step_us, 0.5);
  s.step_p99_us = evaluation::quantile(rec.step_us, 0.99);
  s.log_streamed = in.streamed;
  s.map_load_s = in.times.map_load_s;
  s.log_wait_s = in.times.log_wait_s;
  s.steps_s = in.times.steps_s;
  s.to_first_step_s = in.times.to_first_step_s;
  s.loop_s = in.times.loop_s;
  s.commit_s = in.times.commit_s;
  s.reference = o.reference;
  s.accuracy = std::move(ev.comparison);
  s.relations = std::move(ev.relations);
  s.trajectory_file = o.out;
  s.steps_file = o.steps;
  s.summary_file = o.summary;
  return s;
}

// Step 4: the report pictures, the summary file and the terminal text.
int writeOutputs(const Options& o, const Inputs& in, const RunRecord& rec, const Evaluation& ev,
                 RunSummary& summary, std::ostream& out, std::ostream& err) {
  if (!o.report.empty()) {
    // A 3D map is drawn as its field's slice at z_min (the paper's Fig. 8).
    const mapfile::MapData view = mapfile::planarView(in.map, in.map.meta.z_min_m);
    const MapLayers map{view.occupancy, view.field};
    summary.plots = writeTrackingReport(
        o.report, map, rec.estimates, ev.reference ? *ev.reference : evaluation::Reference{},
        summary.accuracy ? *summary.accuracy : evaluation::Comparison{});
    if (rec.decision) {
      for (const std::string& p :
           writeGlobalReport(o.report, map, rec.at_start, rec.at_convergence,
                                     rec.at_decision, rec.decision->hypothesis_id)) {
        summary.plots.push_back(p);
      }
    }
  }
  if (!o.summary.empty()) io::writeFileAtomically(o.summary, summaryIni(summary));
  writeSummaryText(out, summary);
  if (rec.symmetry_ambiguous > 0) {
    err << "pm-localize: warning: " << rec.symmetry_note << "\n";
  }
  if (!summary.log_error.empty()) {
    err << "pm-localize: the log broke off: " << summary.log_error << "\n"
        << "pm-localize: the outputs hold the " << summary.poses
        << " steps before it and are complete up to there (exit code " << kExitPartial
        << ": partial)\n";
    return kExitPartial;
  }
  return kExitOk;
}

std::string poseText(const Pose2D& p) {
  return fmt("(%.2f", p.x) + fmt(", %.2f", p.y) + fmt(", %.1f deg)", rad2deg(p.theta));
}

// MSL without a compass and no decision: say when the hypotheses left are half-turn
// twins, i.e. the field's symmetry is what holds the decision back (docs/msl.md).
void noteUndecidedSymmetry(const localize::Localizer& localizer, RunRecord& rec) {
  const auto& live = localizer.global().hypotheses();
  for (std::size_t i = 0; i < live.size() && rec.symmetry_note.empty(); ++i) {
    for (std::size_t j = i + 1; j < live.size(); ++j) {
      const Pose2D twin = msl::twinPose(live[i].pose);
      if (std::hypot(twin.x - live[j].pose.x, twin.y - live[j].pose.y) < 0.3 &&
          std::abs(wrapAngle(twin.theta - live[j].pose.theta)) < deg2rad(10)) {
        rec.symmetry_note = "field symmetry: no decision without a compass, the hypotheses left "
                            "include half-turn twins " + poseText(live[i].pose) + " and " +
                            poseText(live[j].pose) + "; use the compass";
        rec.events.push_back(rec.symmetry_note);
        ++rec.symmetry_ambiguous;
        break;
      }
    }
  }
  // Twins need not both survive: on a symmetric field their costs differ by noise only,
  // so the cost pruning may keep one half's hypotheses alone. Those are no evidence for
  // that half, and the user is told so all the same.
  if (rec.symmetry_note.empty() && !live.empty()) {
    rec.symmetry_note = "field symmetry: no decision without a compass, the " +
                        std::to_string(live.size()) +
                        " hypotheses left fit as well turned by 180 degrees (lines alone cannot "
                        "tell the field's halves apart); use the compass";
    rec.events.push_back(rec.symmetry_note);
    ++rec.symmetry_ambiguous;
  }
}

int run(const Options& o, std::ostream& out, std::ostream& err, bool bar_allowed) {
  const Clock::time_point start = Clock::now();
  Inputs in = loadInputs(o);
  in.times.start = start;
  err << "pm-localize: config: "
      << (in.config_file.empty() ? "none given, built-in defaults" : in.config_file) << "\n";
  StepFiles files(o);
  Replay replay(o, in, files);
  RunRecord rec = replay.run(bar_allowed);
  const localize::Localizer& localizer = replay.localizer();
  if (in.camera && o.global && !rec.decision && !in.use_compass) {
    noteUndecidedSymmetry(localizer, rec);
  }
  const Clock::time_point commit_t0 = Clock::now();
  files.commit();
  in.times.commit_s = secondsSince(commit_t0);
  Evaluation ev = evaluate(o, in, rec);
  RunSummary summary = summarize(o, in, rec, localizer, ev);
  return writeOutputs(o, in, rec, ev, summary, out, err);
}

}  // namespace

int runLocalizeTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  Options o;
  try {
    o = parseOptions(argc, argv);
  } catch (const UsageError& e) {
    err << "pm-localize: " << e.what() << "\n\n" << kUsage;
    return kExitUsage;
  }
  if (o.help) {
    out << kUsage;
    return kExitOk;
  }
  try {
    if (o.list_topics) {
      const rosbag::BagListing bag = rosbag::listTopics(o.log);  // throws, says why
      out << o.log << " (" << rosbag::toString(bag.format) << "):\n"
          << rosbag::describeTopics(bag.topics);
      if (bag.error.empty()) return kExitOk;
      err << "pm-localize: the bag broke off: " << bag.error << "\n"
          << "pm-localize: the counts are those before it (exit code " << kExitPartial
          << ": partial)\n";
      return kExitPartial;
    }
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
