// Decision times of Initial Position Computation on the project's two simulators (issue 27,
// docs/global-localisation.md "Deciding sooner"), beside decision_times.cpp's Radish logs:
//
// - RobVigil (libs/sim_robvigil): the tilting laser above 1.8 m against the 3D field of
//   geb079.bt, configs/robvigil.ini, 10 walking people, as the RobVigil global test
//   (libs/sim_robvigil/tests/robvigil_test.cpp) has them. Runs of seeds 11, 12, ... (the
//   test's first seeds, here simulated longer); each run gives kStartsPerRun starts,
//   kStartSpacingS apart along it, so that a start is a robot already driving as well as
//   one at the route's beginning.
// - MSL (libs/sim_msl): the rendered camera through configs/msl.ini's colour table, mirror
//   and scan lines on the 18 x 12 m field, 10 Hz frames as the MSL global test
//   (libs/sim_msl/tests/msl_localize_test.cpp); one start per seed 101, 102, ... at the
//   run's first frame (each seed starts the robot at a random pose).
//
// For each start and compass mode: global localisation from no pose until a decision or
// --max-log-s of log time; correct = within 0.3 m and 10 deg of the simulator's truth at
// the decision (both simulators; the MSL global test asserts 0.2 m / 3 deg, the summary
// prints the largest error of the correct ones). Without a compass the MSL field's
// half-turn symmetry means a decision can only be right up to it: the strict count is
// against the truth, "up to the symmetry" also counts a decision within the tolerance of
// the truth's twin (-x, -y, theta + 180 deg), and "flagged" counts the decisions the twin
// check pm-localize runs (pm/msl/symmetry.hpp) reports as ambiguous. Each start's line
// also gives the chosen hypothesis before the polish, METHOD's score (0: the margin rule
// chose), and the tracker's error 2 s after the decision; the summary counts the wrong
// decisions the tracker had corrected by then (a near miss, not a wrong place).
//
//   nice -n 10 build/bench/decide/sim_decision_times [--sim robvigil|msl|both]
//       [--compass with|none|both] [--starts 50] [--max-log-s 60] [--quiet] [--trace]
//       [--config INI]
//
// --msl-half known: the MSL robot's own half (the half its truth starts in) is [global]'s
// prior region, as for a robot put on the field in its own half at kick-off; a decision
// the region tells from its twin is not flagged (pm/msl/symmetry.hpp).
//
// --config (with --sim robvigil or msl) replaces configs/robvigil.ini or configs/msl.ini:
// its [global] and [lost] are the rules measured.
//
// --trace: before each start's line, one line per cycle until the decision: the live
// hypotheses, whether METHOD's convergence holds, and the margin rule's view (its best's
// windowed-cost ratio to the next, inlier fraction, distance from the truth, and where
// the cycle's cheapest other live hypothesis lies from it), and the hypotheses killed
// within 0.5 m and 15 deg of the truth with the rule that killed them: why a decision
// waits, or why it went wrong.
//
// CPU: the Localizer's calls only (not the simulator, the camera or the tilting stage), on
// one thread (the decision is the same bit for bit on any number). Exit 0 when it ran;
// the figures are for reading, nothing is asserted here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "pm/config/config.hpp"
#include "pm/evaluation/evaluate.hpp"
#include "pm/field/grid2d.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/mapbuild/msl_field.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/msl/camera.hpp"
#include "pm/msl/symmetry.hpp"
#include "pm/sensors/tilting_laser.hpp"
#include "pm/sim_msl/simulator.hpp"
#include "pm/sim_robvigil/simulate.hpp"

namespace {

constexpr double kTolM = 0.3, kTolDeg = 10.0;  // issue 27's "correct"
constexpr int kRobvigilPeople = 10;             // the RobVigil global test's crowd
constexpr std::uint32_t kRobvigilSeed0 = 11;    // the RobVigil global test's first seed
constexpr int kStartsPerRun = 5;
constexpr double kStartSpacingS = 10.0;
constexpr unsigned kMslSeed0 = 101;  // the MSL global test's first seed
constexpr double kMslFrameRateHz = 10.0;
constexpr double kSettleS = 2.0;  // tracking after the decision, then its error is taken

struct Options {
  std::vector<std::string> sims = {"robvigil", "msl"};
  std::vector<bool> compass = {true, false};
  int starts = 50;
  double max_log_s = 60.0;
  bool quiet = false;
  bool trace = false;
  std::string config;  // empty: configs/robvigil.ini or configs/msl.ini
  bool msl_half_known = false;  // --msl-half known: the prior region is the truth's half
};

const pm::bench::BenchArgs kArgs("sim_decision_times",
    "sim_decision_times [--sim robvigil|msl|both] [--compass with|none|both]\n"
    "       [--starts N] [--max-log-s S] [--quiet] [--trace] [--config INI]\n"
    "       [--msl-half unknown|known]");

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quiet" || a == "--trace") {
      (a == "--quiet" ? o.quiet : o.trace) = true;
      continue;
    }
    if (i + 1 >= argc) kArgs.fail(a + " needs a value (or is not an option)");
    const std::string v = argv[++i];
    if (a == "--sim") {
      o.sims = kArgs.oneOrBoth(a, v, "robvigil", "msl");
    } else if (a == "--compass") {
      o.compass = kArgs.compassModes(a, v);
    } else if (a == "--starts") {
      o.starts = static_cast<int>(kArgs.number(a, v, 1, 1000));
    } else if (a == "--max-log-s") {
      o.max_log_s = kArgs.number(a, v, 1, 3600);
    } else if (a == "--config") {
      o.config = v;
    } else if (a == "--msl-half") {
      if (v != "unknown" && v != "known") kArgs.fail("--msl-half: expected unknown or known");
      o.msl_half_known = v == "known";
    } else {
      kArgs.fail("unknown option " + a);
    }
  }
  if (!o.config.empty() && o.sims.size() != 1) kArgs.fail("--config needs --sim robvigil or msl");
  return o;
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double posErr(const pm::Pose2D& a, const pm::Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }
double headErrDeg(const pm::Pose2D& a, const pm::Pose2D& b) {
  return std::abs(pm::rad2deg(pm::wrapAngle(a.theta - b.theta)));
}

// One start: what was decided, when, and how far from the truth.
struct Outcome {
  bool decided = false;
  double pos_m = 0, head_deg = 0;            // decision against the truth
  double twin_pos_m = 0, twin_head_deg = 0;  // MSL: against the truth's half-turn twin
  bool flagged = false;  // MSL without the compass: the twin check calls it ambiguous
  bool with_compass = false;  // the deciding attempt used the compass
  bool symmetric = false;     // MSL: the twin is counted
  double hyp_pos_m = 0, hyp_head_deg = 0;  // the chosen hypothesis before the polish
  int score = 0, held = 0;                 // GlobalDecision's: METHOD's points, held cycles
  bool settled = false, lost_after = false;  // a pose kSettleS after the decision; LOST meanwhile
  double settled_pos_m = 0, settled_head_deg = 0;
  bool settledRight() const {
    return settled && settled_pos_m <= kTolM && settled_head_deg <= kTolDeg;
  }
  double log_s = 0, cpu_s = 0;
  bool correct() const { return decided && pos_m <= kTolM && head_deg <= kTolDeg; }
  bool twinCorrect() const {
    return symmetric && decided && twin_pos_m <= kTolM && twin_head_deg <= kTolDeg;
  }
};

// The summary of one simulator and compass mode, as decision_times prints it.
class Tally {
 public:
  void add(const Outcome& o) {
    ++n_;
    if (!o.decided) {
      ++none_;
      return;
    }
    if (o.correct()) {
      ++correct_;
      max_pos_ = std::max(max_pos_, o.pos_m);
      max_head_ = std::max(max_head_, o.head_deg);
    } else {
      ++wrong_;
      twin_ += o.twinCorrect();
      wrong_settled_ += o.settledRight();
    }
    flagged_ += o.flagged;
    log_s_.push_back(o.log_s);
    cpu_s_.push_back(o.cpu_s);
    within15_ += o.log_s <= 15.0;
  }

  void print(const std::string& what, bool symmetric) const {
    using pm::evaluation::quantile;
    std::printf("%s: %zu starts: %zu correct, %zu wrong (%zu of them right %.0f s later), %zu "
                "undecided", what.c_str(), n_, correct_, wrong_, wrong_settled_, kSettleS, none_);
    if (symmetric) {
      std::printf(" (up to the half-turn symmetry: %zu correct, %zu wrong; %zu decisions flagged "
                  "ambiguous by the twin check)",
                  correct_ + twin_, wrong_ - twin_, flagged_);
    }
    std::printf("; log time median %.1f s, %.0f %% within 15 s, max %.1f s; CPU median %.3f s, "
                "max %.3f s; largest error of the correct %.3f m, %.2f deg\n",
                quantile(log_s_, 0.5), 100.0 * static_cast<double>(within15_) / double(n_),
                quantile(log_s_, 1.0), quantile(cpu_s_, 0.5), quantile(cpu_s_, 1.0), max_pos_,
                max_head_);
    std::fflush(stdout);
  }

 private:
  std::size_t n_ = 0, correct_ = 0, wrong_ = 0, none_ = 0, twin_ = 0, flagged_ = 0,
              within15_ = 0, wrong_settled_ = 0;
  std::vector<double> log_s_, cpu_s_;
  double max_pos_ = 0, max_head_ = 0;
};

void printStart(const std::string& what, const Outcome& r) {
  const char* verdict = !r.decided ? "undecided"
                        : r.correct() ? "correct"
                        : r.twinCorrect() ? "TWIN"
                                          : "WRONG";
  std::printf("  %s: %-9s %7.3f m %6.2f deg  log %5.1f s  cpu %.3f s", what.c_str(), verdict,
              r.pos_m, r.head_deg, r.log_s, r.cpu_s);
  if (r.decided) {
    std::printf("  (hypothesis %.3f m %.2f deg, score %d, held %d; %.0f s later %s%.3f m %.2f deg)",
                r.hyp_pos_m, r.hyp_head_deg, r.score, r.held, kSettleS,
                r.lost_after ? "LOST, " : "", r.settled_pos_m, r.settled_head_deg);
  }
  std::printf("%s%s\n",
              r.decided && !r.with_compass ? "  (decided without the compass)" : "",
              r.flagged ? "  (flagged ambiguous)" : "");
}

// One thread: the CPU measured is the calling thread's.
pm::localize::LocalizerParams oneThread(pm::localize::LocalizerParams p) {
  p.global.threads = 1;
  return p;
}

// Drives one Localizer through a start: the caller feeds odometry and compass with the
// CPU counted, and each scan through step(), which records the decision.
class StartRun {
 public:
  StartRun(const pm::field::DistanceField& field, const pm::field::OccupancyGrid2D& occ,
           const pm::localize::LocalizerParams& p, bool use_compass, bool symmetric,
           bool trace)
      : loc_(field, occ, oneThread(p)), use_compass_(use_compass), trace_(trace) {
    out_.symmetric = symmetric;
    counted([&] { loc_.startGlobal({}, use_compass_); });
  }
  void odometry(double t, const pm::Pose2D& odo) {
    counted([&] { loc_.addOdometry(t, odo); });
  }
  void compass(double t, double heading) {
    if (use_compass_) counted([&] { loc_.addCompass(t, heading); });
  }
  enum class Step { kGoOn, kDecided, kDone };
  // kDecided at the decision, kDone kSettleS of tracking after it (or out of time).
  Step scan(double t, const pm::PointCloud& pts, const pm::Pose2D& truth, double max_log_s) {
    if (!t0_) t0_ = t;
    pm::localize::LocalizerStep st;
    counted([&] { st = loc_.addScan(t, pts); });
    if (out_.decided) return settling(t, st, truth);
    out_.log_s = t - *t0_;
    if (trace_ && st.global) traceCycle(*st.global, truth);
    if (st.state != pm::localize::LocalizerState::kTracking) {
      return out_.log_s >= max_log_s ? Step::kDone : Step::kGoOn;
    }
    out_.decided = true;
    out_.with_compass = st.global && st.global->with_compass;
    decided_pose_ = st.estimate.pose;
    if (st.global && st.global->decision) {
      const pm::global::GlobalDecision& d = *st.global->decision;
      decided_start_ = d.start_pose;
      out_.hyp_pos_m = posErr(d.hypothesis_pose, truth);
      out_.hyp_head_deg = headErrDeg(d.hypothesis_pose, truth);
      out_.score = d.score;
      out_.held = d.held;
    }
    out_.pos_m = posErr(decided_pose_, truth);
    out_.head_deg = headErrDeg(decided_pose_, truth);
    const pm::Pose2D twin = pm::msl::twinPose(truth);
    out_.twin_pos_m = posErr(decided_pose_, twin);
    out_.twin_head_deg = headErrDeg(decided_pose_, twin);
    return Step::kDecided;
  }
  Outcome& outcome() { return out_; }
  const pm::Pose2D& decidedPose() const { return decided_pose_; }
  const pm::Pose2D& decidedStart() const { return decided_start_; }

 private:
  // After the decision: the tracker's pose kSettleS later (a near miss the tracker
  // corrects at once is told from a wrong place).
  Step settling(double t, const pm::localize::LocalizerStep& st, const pm::Pose2D& truth) {
    if (st.state == pm::localize::LocalizerState::kLost) out_.lost_after = true;
    if (t - *t0_ - out_.log_s < kSettleS - 1e-6) return Step::kGoOn;
    out_.settled = st.pose_valid;
    out_.settled_pos_m = posErr(st.estimate.pose, truth);
    out_.settled_head_deg = headErrDeg(st.estimate.pose, truth);
    return Step::kDone;
  }

  template <class F>
  void counted(F f) {
    if (out_.decided) {  // the CPU is the decision's
      f();
      return;
    }
    const double c0 = threadCpuSeconds();
    f();
    out_.cpu_s += threadCpuSeconds() - c0;
  }

  void traceCycle(const pm::global::GlobalCycle& g, const pm::Pose2D& truth) const {
    std::printf("    t %5.1f s attempt %d live %3zu%s", out_.log_s, g.attempt, g.live,
                g.converged ? " converged" : "");
    if (g.margin) {
      std::printf("  margin ratio %.3f inlier %.2f best %.2f m %.1f deg", g.margin->ratio,
                  g.margin->inlier_fraction, posErr(g.margin->best_pose, truth),
                  headErrDeg(g.margin->best_pose, truth));
      // The live rival with the lowest cost of this cycle (not windowed): where it is.
      const pm::global::HypothesisSnapshot* rival = nullptr;
      for (const pm::global::HypothesisSnapshot& h : g.hypotheses) {
        if (h.state == pm::global::HypothesisState::kAlive && h.id != g.margin->best_id &&
            (!rival || h.cost < rival->cost)) {
          rival = &h;
        }
      }
      if (rival) {
        std::printf(" rival %.2f m %.0f deg from it", posErr(rival->pose, g.margin->best_pose),
                    headErrDeg(rival->pose, g.margin->best_pose));
      }
    }
    for (const pm::global::HypothesisSnapshot& h : g.hypotheses) {
      if (h.state == pm::global::HypothesisState::kKilled && posErr(h.pose, truth) <= 0.5 &&
          headErrDeg(h.pose, truth) <= 15.0) {
        std::printf("  killed near the truth: %u (%s, %.2f m)", h.id, pm::global::toString(h.reason),
                    posErr(h.pose, truth));
      }
    }
    std::printf("%s%s\n", g.note.empty() ? "" : "  ", g.note.c_str());
  }

  pm::localize::Localizer loc_;
  bool use_compass_;
  bool trace_;
  std::optional<double> t0_;
  Outcome out_;
  pm::Pose2D decided_pose_, decided_start_;
};

// ---- RobVigil ----

const std::string kGeb079 = PM_SHARED_DATASETS "/octomap/geb079.bt";

struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "pm-simdecide-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot make a temporary folder");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// The band above 1.8 m, built by pm-map-build with its defaults as the RobVigil tests do,
// written and read back (the field the tests and pm-localize match against).
pm::mapfile::MapData robvigilMap(const std::string& dir) {
  const std::string out = dir + "/band.pmmap";
  const std::vector<std::string> args = {"pm-map-build", kGeb079, "--out", out, "--quiet"};
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream sout, serr;
  if (pm::mapbuild::runMapBuildTool(int(argv.size()), argv.data(), sout, serr) != 0) {
    throw std::runtime_error("pm-map-build " + kGeb079 + ": " + serr.str());
  }
  return pm::mapfile::readPmMap(out);
}

// A simulated run read back: its events, each scan's points through the tilting stage
// (empty for other events and the first scan), and the truth at each scan.
struct RobvigilRun {
  std::vector<pm::mrpt_io::LogEvent> events;
  std::vector<pm::PointCloud> points;
  std::vector<pm::Pose2D> truth;  // per event, meaningful for scans
  std::vector<char> usable;       // a scan after the first (the sweep direction is known)
};

RobvigilRun simulateRobvigil(const std::string& dir, std::uint32_t seed, double seconds,
                             const pm::config::LocalizeConfig& cfg) {
  pm::sim_robvigil::SimParams p;
  p.seconds = seconds;
  p.people = kRobvigilPeople;
  p.seed = seed;
  pm::sim_robvigil::simulate(kGeb079, dir, p);
  pm::mrpt_io::RawlogReadOptions opts;
  opts.sensor_label = "TILT_LASER";
  opts.read_compass = true;
  opts.compass_label = "COMPASS";
  pm::mrpt_io::RawlogContents log = pm::mrpt_io::readRawlog(dir + "/log.rawlog", opts);
  if (!log.error.empty()) throw std::runtime_error(dir + "/log.rawlog: " + log.error);
  const std::vector<pm::io::TumPose> truth = pm::io::readTum(dir + "/truth.tum");
  RobvigilRun run;
  run.events = std::move(log.events);
  run.points.resize(run.events.size());
  run.truth.resize(run.events.size());
  run.usable.assign(run.events.size(), 0);
  pm::sensors::TiltRateEstimator rates(*cfg.tilting);
  bool first_scan = true;
  std::size_t k = 0;
  for (std::size_t i = 0; i < run.events.size(); ++i) {
    const pm::mrpt_io::LogEvent& e = run.events[i];
    if (e.type != pm::mrpt_io::LogEvent::Type::kScan) continue;
    while (k + 1 < truth.size() && truth[k].t < e.scan.t - 1e-3) ++k;
    if (truth.empty() || std::abs(truth[k].t - e.scan.t) > 1e-3) {
      throw std::runtime_error(dir + "/truth.tum: no pose at the scan of " + e.where);
    }
    run.truth[i] = truth[k].pose;
    pm::sensors::LoggedTiltPoints tp = pm::sensors::loggedTiltingScanToPoints(e.scan, *cfg.tilting, rates);
    if (!tp.error.empty()) throw std::runtime_error(dir + "/log.rawlog " + e.where + ": " + tp.error);
    run.points[i] = std::move(tp.points);
    run.usable[i] = !first_scan;
    first_scan = false;
  }
  return run;
}

// Global localisation from the first scan with points at or after start_s of the run; the
// last odometry and compass reading before it are handed over first (a robot switched
// on knows where its wheels and its compass are).
Outcome robvigilStart(const RobvigilRun& run, const pm::mapfile::MapData& map,
                      const pm::config::LocalizeConfig& cfg, double start_s, bool use_compass,
                      double max_log_s, bool trace) {
  using Type = pm::mrpt_io::LogEvent::Type;
  const double t_run = run.events.front().t;
  std::size_t first = 0;
  while (first < run.events.size() &&
         !(run.usable[first] && run.events[first].t >= t_run + start_s &&
           run.points[first].cols() > 0)) {
    ++first;
  }
  if (first == run.events.size()) throw std::runtime_error("a start past the end of the run");
  StartRun sr(map.matchField(), map.occupancy, cfg.localizer, use_compass, false, trace);
  for (const Type type : {Type::kOdometry, Type::kCompass}) {
    for (std::size_t i = first; i-- > 0;) {
      const pm::mrpt_io::LogEvent& e = run.events[i];
      if (e.type != type) continue;
      if (type == Type::kOdometry) sr.odometry(e.t, e.odometry);
      else sr.compass(e.t, e.compass_heading_rad);
      break;
    }
  }
  for (std::size_t i = first; i < run.events.size(); ++i) {
    const pm::mrpt_io::LogEvent& e = run.events[i];
    if (e.type == Type::kOdometry) sr.odometry(e.t, e.odometry);
    else if (e.type == Type::kCompass) sr.compass(e.t, e.compass_heading_rad);
    else if (run.usable[i] &&
             sr.scan(e.scan.t, run.points[i], run.truth[i], max_log_s) == StartRun::Step::kDone) {
      return sr.outcome();
    }
  }
  return sr.outcome();  // the run ended first (it is simulated long enough not to)
}

void runRobvigil(const Options& o) {
  const TempDir tmp;
  const std::string ini = o.config.empty() ? PM_SOURCE_DIR "/configs/robvigil.ini" : o.config;
  const pm::config::LocalizeConfig cfg = pm::config::loadLocalizeConfig(ini);
  if (!cfg.tilting) throw std::runtime_error(ini + " has no [tilting_laser] section");
  const pm::mapfile::MapData map = robvigilMap(tmp.path);
  const int runs = (o.starts + kStartsPerRun - 1) / kStartsPerRun;
  const double seconds = (kStartsPerRun - 1) * kStartSpacingS + o.max_log_s + kSettleS + 1.0;
  std::vector<Tally> tallies(o.compass.size());
  int done = 0;
  for (int r = 0; r < runs; ++r) {
    const std::uint32_t seed = kRobvigilSeed0 + std::uint32_t(r);
    const std::string dir = tmp.path + "/run" + std::to_string(seed);
    std::filesystem::create_directories(dir);
    const RobvigilRun run = simulateRobvigil(dir, seed, seconds, cfg);
    for (int s = 0; s < kStartsPerRun && done < o.starts; ++s, ++done) {
      for (std::size_t c = 0; c < o.compass.size(); ++c) {
        const Outcome out =
            robvigilStart(run, map, cfg, s * kStartSpacingS, o.compass[c], o.max_log_s, o.trace);
        tallies[c].add(out);
        if (!o.quiet) {
          char what[96];
          std::snprintf(what, sizeof what, "robvigil %s seed %u start %4.0f s",
                        o.compass[c] ? "compass" : "none", seed, s * kStartSpacingS);
          printStart(what, out);
        }
      }
    }
    std::filesystem::remove_all(dir);
  }
  for (std::size_t c = 0; c < o.compass.size(); ++c) {
    tallies[c].print(std::string("RobVigil, ") + (o.compass[c] ? "simulated compass" : "no compass"),
                     false);
  }
}

// ---- MSL ----

struct MslSetup {
  pm::mapbuild::MslMapSpec spec;
  pm::field::OccupancyGrid2D occupancy;
  pm::field::GridField2D field;
  pm::config::LocalizeConfig cfg;
};

// The field and configs/msl.ini as the MSL global test builds them, the localiser's
// sections read through the loader pm-localize uses.
MslSetup mslSetup(const std::string& ini) {
  MslSetup s;
  s.spec = pm::mapbuild::loadMslFieldIni(PM_SOURCE_DIR "/configs/msl-field-18x12.ini");
  s.occupancy = pm::mapbuild::rasteriseMslField(s.spec.field, s.spec.resolution_m);
  s.field = pm::field::GridField2D::build(s.occupancy, pm::field::FieldParams{});
  s.cfg = pm::config::loadLocalizeConfig(ini);
  if (!s.cfg.vision) throw std::runtime_error(ini + " has no [mirror] section");
  return s;
}

// The frames of one seed's run as the camera turns them into points, rendered once and
// shared by both compass modes, only as far as a start asks for.
class MslFrames {
 public:
  struct Frame {
    double t = 0;
    pm::Pose2D truth, odometry;
    double compass_rad = 0;
    pm::PointCloud points;
  };
  MslFrames(const MslSetup& s, unsigned seed, double seconds)
      : sim_(s.spec.field, s.cfg.vision->mirror, params(seed, seconds)),
        cam_(*s.cfg.vision, pm::vision::ColourLut::fromHsvBoxes(
                                s.cfg.vision->lut.boxes(), s.cfg.vision->lut.bits_per_channel)) {}
  std::size_t count() const { return sim_.frameCount(); }
  const Frame& at(std::size_t k) {
    while (frames_.size() <= k) {
      const pm::sim_msl::SimFrame f = sim_.frame(frames_.size());
      frames_.push_back({f.t, f.truth, f.odometry, f.compass_rad, cam_.process(f.image).points});
    }
    return frames_[k];
  }

 private:
  static pm::sim_msl::MslSimParams params(unsigned seed, double seconds) {
    pm::sim_msl::MslSimParams p;
    p.seconds = seconds;
    p.seed = seed;
    p.frame_rate_hz = kMslFrameRateHz;
    return p;
  }
  pm::sim_msl::MslSimulator sim_;
  pm::msl::MslCamera cam_;
  std::vector<Frame> frames_;
};

Outcome mslStart(const MslSetup& s, MslFrames& frames, bool use_compass, double max_log_s,
                 bool trace, bool half_known) {
  // --msl-half known: the half the truth starts in, as a robot put on the field in its own
  // half at kick-off.
  pm::localize::LocalizerParams lp = s.cfg.localizer;
  if (half_known) pm::msl::setOwnHalfAsPrior(lp.global, frames.at(0).truth.x);
  StartRun sr(s.field, s.occupancy, lp, use_compass, true, trace);
  for (std::size_t k = 0; k < frames.count(); ++k) {
    const MslFrames::Frame& f = frames.at(k);
    sr.odometry(f.t, f.odometry);
    sr.compass(f.t, f.compass_rad);
    const StartRun::Step step = sr.scan(f.t, f.points, f.truth, max_log_s);
    if (step == StartRun::Step::kDone) return sr.outcome();
    if (step != StartRun::Step::kDecided) continue;
    Outcome& out = sr.outcome();
    if (!out.with_compass) {
      // As pm-localize checks a decision taken without the compass (docs/msl.md).
      const pm::global::GlobalParams& g = lp.global;
      out.flagged = !pm::msl::regionTellsTheHalf(sr.decidedStart(), g) &&
                    pm::msl::checkSymmetry(s.field, f.points, sr.decidedPose(), g.score_ratio,
                                           lp.tracking.match)
                        .ambiguous;
    }
  }
  return sr.outcome();
}

void runMsl(const Options& o) {
  const MslSetup s = mslSetup(o.config.empty() ? PM_SOURCE_DIR "/configs/msl.ini" : o.config);
  std::vector<Tally> tallies(o.compass.size());
  for (int i = 0; i < o.starts; ++i) {
    const unsigned seed = kMslSeed0 + unsigned(i);
    MslFrames frames(s, seed, o.max_log_s + kSettleS + 1.0);
    for (std::size_t c = 0; c < o.compass.size(); ++c) {
      const Outcome out =
          mslStart(s, frames, o.compass[c], o.max_log_s, o.trace, o.msl_half_known);
      tallies[c].add(out);
      if (!o.quiet) {
        char what[64];
        std::snprintf(what, sizeof what, "msl %s seed %u", o.compass[c] ? "compass" : "none", seed);
        printStart(what, out);
      }
    }
  }
  for (std::size_t c = 0; c < o.compass.size(); ++c) {
    tallies[c].print(std::string("MSL, ") + (o.compass[c] ? "simulated compass" : "no compass"),
                     true);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    for (const std::string& sim : o.sims) (sim == "robvigil" ? runRobvigil : runMsl)(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_decision_times: %s\n", e.what());
    return 1;
  }
  return 0;
}
