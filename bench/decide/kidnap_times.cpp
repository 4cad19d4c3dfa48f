// The kidnapped robot on the Radish logs (issue 27, docs/global-localisation.md, "Kidnapped
// robot: >= 10 splices per log"): for each log and compass mode, --splices kidnaps spread
// over the log (libs/localize/tests/radish_harness.hpp, spreadSplices): tracked from the
// reference pose at a0 for 30 s of log, then carried at a1 more than 10 m to b0 with its
// odometry and clock running on smoothly (splice). Per splice: whether it tracked right
// before the jump; the detection (log time from the jump to the first LOST step, "never"
// within --after-s); the wrong poses published (pose_valid, farther than 1 m or 20 deg from
// the reference) between the jump and the detection and after it; the recovery (the first
// TRACKING step within 0.3 m and 10 deg after the jump); the longest stretch tracking a
// wrong pose after the detection (a wrong recovery when longer than 2 s); LOST steps
// after the recovery; the CPU per scan (addScan, this thread: mean and max; and the
// process's mean, which counts any helper thread). A summary per log and mode.
//
//   nice -n 10 build/bench/decide/kidnap_times [--log intel|fr079|both]
//       [--compass with|none|both] [--splices 10] [--after-s 60] [--config INI] [--quiet]
//       [--clean] [--splice A0,A1,B0]... [--trace K]
//
// --config replaces configs/radish.ini: the whole Localizer config ([tracking] ... [lost]
// and whatever else LocalizerParams reads) is the one measured; [global] threads = 1.
// --clean: the same a0s without a splice, each tracked for 30 s + --after-s: false LOST
// steps (there must be none), wrong poses, the largest error.
// --splice A0,A1,B0 (repeatable): these splices instead of the spread ones (the ctest's
// four: --log intel --splice 3000,3300,11000 --splice 9000,9300,5000 ...).
// --trace K: every step of splice K (0-based) from 2 s before the jump to the recovery:
// state, the tracker's step, its match's inlier fraction, the fit at the estimate
// (Localizer::lastFit), the fast rule's sum and the filtered inlier fraction, the error.
// Exit 0 when it ran; the figures are for reading, nothing is asserted here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "radish_harness.hpp"

namespace {

using pm::test::RadishData;
using pm::test::SpliceScans;

struct Options {
  std::vector<std::string> logs = {"intel", "fr079"};
  std::vector<bool> compass = {true, false};
  int splices = 10;
  double after_s = 60.0;
  std::string config = PM_SOURCE_DIR "/configs/radish.ini";
  bool quiet = false;
  bool clean = false;
  std::vector<SpliceScans> fixed;
  int trace = -1;
};

const pm::bench::BenchArgs kArgs("kidnap_times",
    "kidnap_times [--log intel|fr079|both] [--compass with|none|both] [--splices N]\n"
    "       [--after-s S] [--config INI] [--quiet] [--clean] [--splice A0,A1,B0]...\n"
    "       [--trace K]");

SpliceScans spliceOption(const std::string& v) {
  unsigned long a0 = 0, a1 = 0, b0 = 0;
  char tail = 0;
  if (std::sscanf(v.c_str(), "%lu,%lu,%lu%c", &a0, &a1, &b0, &tail) != 3 || a1 <= a0) {
    kArgs.fail("--splice takes A0,A1,B0 (scan indices, A0 < A1), got '" + v + "'");
  }
  return SpliceScans{a0, a1, b0};
}

void parseValue(Options& o, const std::string& a, const std::string& v) {
  if (a == "--log") {
    o.logs = kArgs.oneOrBoth(a, v, "intel", "fr079");
  } else if (a == "--compass") {
    o.compass = kArgs.compassModes(a, v);
  } else if (a == "--splices") {
    o.splices = static_cast<int>(kArgs.number(a, v, 1, 200));
  } else if (a == "--after-s") {
    o.after_s = kArgs.number(a, v, 5, 3600);
  } else if (a == "--config") {
    o.config = v;
  } else if (a == "--splice") {
    o.fixed.push_back(spliceOption(v));
  } else if (a == "--trace") {
    o.trace = static_cast<int>(kArgs.number(a, v, 0, 199));
  } else {
    kArgs.fail("unknown option " + a);
  }
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quiet" || a == "--clean") {
      (a == "--quiet" ? o.quiet : o.clean) = true;
      continue;
    }
    if (i + 1 >= argc) kArgs.fail(a + " needs a value (or is not an option)");
    parseValue(o, a, argv[++i]);
  }
  return o;
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The config's Localizer, on one thread as decision_times runs it (the CPU measured is the
// calling thread's; the decisions are the same on any count).
pm::localize::LocalizerParams benchParams(const RadishData& d) {
  pm::localize::LocalizerParams p = d.config.localizer;
  p.global.threads = 1;
  return p;
}

// The step's pose against the reference: right (the recovery's tolerance), wrong (the
// issue's published wrong pose) or neither.
struct Judged {
  bool valid = false, right = false, wrong = false;
  double dist_m = 0.0, dth_deg = 0.0;
};

Judged judge(const RadishData& d, const pm::test::Item& it, const pm::localize::LocalizerStep& s) {
  Judged j;
  j.valid = s.pose_valid;
  if (!s.pose_valid || !d.scans[it.scan].truth) return j;
  pm::test::poseError(d.scans[it.scan], s.estimate.pose, &j.dist_m, &j.dth_deg);
  j.right = j.dist_m <= 0.3 && j.dth_deg <= 10.0;
  j.wrong = j.dist_m > 1.0 || j.dth_deg > 20.0;
  return j;
}

// CPU of one run: addScan on this thread per scan, and the process over the run.
struct Cpu {
  double sum = 0.0, max = 0.0, process = 0.0;
  std::size_t scans = 0;
  void add(double s) {
    sum += s;
    max = std::max(max, s);
    ++scans;
  }
  double mean() const { return scans ? sum / static_cast<double>(scans) : 0.0; }
  double processMean() const { return scans ? process / static_cast<double>(scans) : 0.0; }
};

struct KidnapOutcome {
  SpliceScans s;
  double jump_m = 0.0;
  bool tracked_before = true;
  std::optional<double> detect_s, recover_s;
  int wrong_before = 0, wrong_after = 0;  // published wrong poses: before / after detection
  // Tracker steps between the jump and the detection: matches it used and rejected, and
  // the best fraction of a used match's points near the map (why the fast LOST rule,
  // which weighs rejected matches only, was slow: the new place's scan still fit).
  int used_before = 0, rejected_before = 0;
  double best_used_inlier = 0.0;
  double longest_wrong_after_s = 0.0;     // tracking a wrong pose, after the detection
  int lost_after_recovery = 0;
  Cpu cpu;
};

// A global cycle's view in a trace line: live hypotheses, attempt, the margin rule's best
// (its ratio to the next, its error against the reference) and the cycle's note.
std::string globalView(const RadishData& d, const pm::test::Item& it,
                       const pm::global::GlobalCycle& g) {
  char buf[160];
  double dist = 0.0, dth = 0.0;
  if (g.margin) pm::test::poseError(d.scans[it.scan], g.margin->best_pose, &dist, &dth);
  std::snprintf(buf, sizeof buf, " | global attempt %d%s, %zu live, best ratio %.2f at %.2f m "
                "%.1f deg", g.attempt, g.with_compass ? " (compass)" : "", g.live,
                g.margin ? g.margin->ratio : -1.0, dist, dth);
  return buf + (g.note.empty() ? "" : " | " + g.note);
}

void printTrace(const RadishData& d, const pm::test::Item& it, double dt,
                const pm::localize::Localizer& loc, const pm::localize::LocalizerStep& s,
                const Judged& j) {
  const bool tr = s.tracking.has_value();
  char pose[48] = "no pose";
  if (j.valid) std::snprintf(pose, sizeof pose, "%.3f m %.2f deg", j.dist_m, j.dth_deg);
  std::printf("    %+6.2f s %-12s %-12s match %.2f fit %.2f sum %.3f filtered %.2f  %s%s\n", dt,
              toString(s.state), tr ? toString(s.tracking->step_state) : "-",
              tr ? s.tracking->match.inlier_fraction : 0.0, loc.lastFit(), loc.lostEvidence(),
              loc.inlierFiltered(), pose, s.global ? globalView(d, it, *s.global).c_str() : "");
}

// One step after the jump (dt = log time since it) into the outcome.
struct AfterJump {
  bool in_wrong = false;
  double wrong_since = 0.0;
  void step(KidnapOutcome& o, double dt, const pm::localize::LocalizerStep& s, const Judged& j) {
    const bool lost = s.state == pm::localize::LocalizerState::kLost;
    const bool tracking = s.state == pm::localize::LocalizerState::kTracking;
    if (o.recover_s && lost) ++o.lost_after_recovery;
    if (!o.detect_s && lost) o.detect_s = dt;
    if (!o.recover_s && tracking && j.right) o.recover_s = dt;
    if (j.wrong) (o.detect_s ? o.wrong_after : o.wrong_before) += 1;
    if (!o.detect_s && s.tracking) {
      const bool used = s.tracking->step_state == pm::track::StepState::kTracking;
      (used ? o.used_before : o.rejected_before) += 1;
      if (used) o.best_used_inlier = std::max(o.best_used_inlier, s.tracking->match.inlier_fraction);
    }
    if (o.detect_s && tracking && j.wrong) {
      if (!in_wrong) wrong_since = dt;
      in_wrong = true;
      o.longest_wrong_after_s = std::max(o.longest_wrong_after_s, dt - wrong_since);
    } else {
      in_wrong = false;
    }
  }
};

KidnapOutcome runSplice(const RadishData& d, const SpliceScans& k, bool use_compass,
                        double after_s, bool trace) {
  KidnapOutcome o;
  o.s = k;
  const pm::Pose2D& from = *d.scans[k.a1 - 1].truth;
  const pm::Pose2D& to = *d.scans[k.b0].truth;
  o.jump_m = std::hypot(from.x - to.x, from.y - to.y);
  pm::localize::Localizer loc(d.map.field, d.map.occupancy, benchParams(d));
  loc.startTracking(*d.scans[k.a0].truth, use_compass);
  const std::vector<pm::test::Item> items = pm::test::splice(d, k.a0, k.a1, k.b0);
  const double t_jump = pm::test::spliceTime(d, items, k.a0, k.a1);
  AfterJump after;
  double scan_cpu = 0.0;
  std::size_t scan_steps = 0;  // part one holds scans a0 .. a1 - 1
  double t_after = t_jump;
  const double p0 = processCpuSeconds();
  pm::test::replay(
      d, items, 0, loc, use_compass,
      [&](const pm::test::Item& it, const pm::localize::LocalizerStep& s) {
        o.cpu.add(scan_cpu);
        const Judged j = judge(d, it, s);
        // After the jump, time since it on a clock that never runs back: the raw logs'
        // stamps step back now and then (Intel's bursts), which made a detection "-0.2 s".
        const bool before = scan_steps++ < k.a1 - k.a0;
        if (!before) t_after = std::max(t_after, it.t);
        const double dt = (before ? it.t : t_after) - t_jump;
        if (trace && dt >= -2.0 && !o.recover_s) printTrace(d, it, dt, loc, s, j);
        if (before) {
          o.tracked_before = o.tracked_before &&
                             s.state == pm::localize::LocalizerState::kTracking && j.right;
          return true;
        }
        after.step(o, dt, s, j);
        return dt < after_s;
      },
      &scan_cpu);
  o.cpu.process = processCpuSeconds() - p0;
  return o;
}

std::string seconds(const std::optional<double>& s) {
  if (!s) return "never";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", *s);
  return buf;
}

void printOutcome(const RadishData& d, bool use_compass, const KidnapOutcome& o) {
  std::printf(
      "  %s %s splice %5zu,%5zu -> %5zu (%4.1f m): %s before; LOST %-7s right %-7s "
      "wrong poses %3d before / %3d after; matches before it %2d used (best inliers %.2f) / "
      "%2d rejected; wrong tracking after %.1f s; LOST after recovery %d; cpu %.3f / %.2f ms "
      "(process %.3f ms)\n",
      d.name.c_str(), use_compass ? "compass" : "none", o.s.a0, o.s.a1, o.s.b0, o.jump_m,
      o.tracked_before ? "right" : "NOT RIGHT", seconds(o.detect_s).c_str(),
      seconds(o.recover_s).c_str(), o.wrong_before, o.wrong_after, o.used_before,
      o.best_used_inlier, o.rejected_before, o.longest_wrong_after_s,
      o.lost_after_recovery, 1e3 * o.cpu.mean(), 1e3 * o.cpu.max, 1e3 * o.cpu.processMean());
}

// Median / max of times with "never" as infinity (printed as such).
std::string medianMax(const std::vector<double>& v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "median %.1f s, max %.1f s", pm::evaluation::quantile(v, 0.5),
                pm::evaluation::quantile(v, 1.0));
  return buf;
}

void summarise(const RadishData& d, bool use_compass, const std::vector<KidnapOutcome>& all) {
  using pm::evaluation::quantile;
  std::size_t before = 0, det1 = 0, det_never = 0, rec5 = 0, rec_never = 0, wrong_rec = 0;
  std::size_t lost_after = 0;
  std::vector<double> det, rec, wb, wa, cpu_mean, cpu_max, proc_mean;
  for (const KidnapOutcome& o : all) {
    before += o.tracked_before;
    det.push_back(o.detect_s.value_or(INFINITY));
    det1 += o.detect_s && *o.detect_s <= 1.0;
    det_never += !o.detect_s;
    rec.push_back(o.recover_s.value_or(INFINITY));
    rec5 += o.recover_s && *o.recover_s <= 5.0;
    rec_never += !o.recover_s;
    wrong_rec += o.longest_wrong_after_s > 2.0;
    lost_after += o.lost_after_recovery > 0;
    wb.push_back(o.wrong_before);
    wa.push_back(o.wrong_after);
    cpu_mean.push_back(o.cpu.mean());
    cpu_max.push_back(o.cpu.max);
    proc_mean.push_back(o.cpu.processMean());
  }
  const double n = static_cast<double>(all.size());
  std::printf(
      "%s, %s: %zu splices, %zu tracked right before; detection within 1 s %.0f %%, %s, "
      "%zu never; right pose again within 5 s %.0f %%, %s, %zu never; wrong poses published "
      "before the detection median %.0f, max %.0f (after it: median %.0f, max %.0f); wrong "
      "recoveries (> 2 s) %zu; LOST after recovery in %zu; CPU per scan mean %.3f ms "
      "(process %.3f ms), max %.2f ms\n",
      d.name.c_str(), use_compass ? "reference compass" : "no compass", all.size(), before,
      100.0 * static_cast<double>(det1) / n, medianMax(det).c_str(), det_never,
      100.0 * static_cast<double>(rec5) / n, medianMax(rec).c_str(), rec_never, quantile(wb, 0.5),
      quantile(wb, 1.0), quantile(wa, 0.5), quantile(wa, 1.0), wrong_rec, lost_after,
      1e3 * quantile(cpu_mean, 0.5), 1e3 * quantile(proc_mean, 0.5), 1e3 * quantile(cpu_max, 1.0));
  std::fflush(stdout);
}

std::vector<SpliceScans> splicesFor(const RadishData& d, const Options& o) {
  if (!o.fixed.empty()) {
    for (const SpliceScans& s : o.fixed) {
      const std::size_t n = d.scans.size();
      const std::string what = "--splice " + std::to_string(s.a0) + "," + std::to_string(s.a1) +
                               "," + std::to_string(s.b0) + ": ";
      if (s.a1 >= n || s.b0 >= n) {
        throw std::invalid_argument(what + d.name + " has " + std::to_string(n) + " scans");
      }
      if (!d.scans[s.a0].truth || !d.scans[s.a1 - 1].truth || !d.scans[s.b0].truth) {
        throw std::invalid_argument(what + "no reference pose at a0, a1 - 1 or b0");
      }
    }
    return o.fixed;
  }
  pm::test::SpliceRules r;
  r.after_s = o.after_s;
  return pm::test::spreadSplices(d, o.splices, r);
}

// The splices and, measured here, what spreadSplices promises: the shortest jump, the
// closest two landings, the least log after a landing.
void printSplices(const RadishData& d, const std::vector<SpliceScans>& splices) {
  double jump = INFINITY, apart = INFINITY, after = INFINITY, lead = INFINITY;
  std::string list;
  for (std::size_t i = 0; i < splices.size(); ++i) {
    const SpliceScans& s = splices[i];
    const pm::Pose2D& b = *d.scans[s.b0].truth;
    const pm::Pose2D& a = *d.scans[s.a1 - 1].truth;
    jump = std::min(jump, std::hypot(b.x - a.x, b.y - a.y));
    lead = std::min(lead, d.scans[s.a1].t - d.scans[s.a0].t);
    after = std::min(after, d.scans.back().t - d.scans[s.b0].t);
    for (std::size_t j = 0; j < i; ++j) {
      const pm::Pose2D& c = *d.scans[splices[j].b0].truth;
      apart = std::min(apart, std::hypot(b.x - c.x, b.y - c.y));
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%zu,%zu->%zu (%.1f, %.1f)", i ? "; " : "", s.a0, s.a1, s.b0,
                  b.x, b.y);
    list += buf;
  }
  std::printf("%s: %zu splices a0,a1->b0 (landing x, y): %s\n", d.name.c_str(), splices.size(),
              list.c_str());
  std::printf("%s: shortest jump %.1f m, closest landings %.1f m apart, least lead %.1f s, least "
              "log after a landing %.1f s\n",
              d.name.c_str(), jump, apart, lead, after);
}

void runKidnaps(const RadishData& d, const std::vector<SpliceScans>& splices, bool use_compass,
                const Options& o) {
  std::vector<KidnapOutcome> all;
  for (std::size_t k = 0; k < splices.size(); ++k) {
    const bool trace = o.trace == static_cast<int>(k);
    all.push_back(runSplice(d, splices[k], use_compass, o.after_s, trace));
    if (!o.quiet || trace) printOutcome(d, use_compass, all.back());
  }
  summarise(d, use_compass, all);
}

// --clean: from each a0, no splice, lead_s + after_s of log.
struct CleanOutcome {
  int lost = 0, wrong = 0, no_pose = 0;
  double max_dist_m = 0.0, max_dth_deg = 0.0;
  Cpu cpu;
};

CleanOutcome runClean(const RadishData& d, std::size_t a0, bool use_compass, double run_s) {
  CleanOutcome o;
  pm::localize::Localizer loc(d.map.field, d.map.occupancy, benchParams(d));
  loc.startTracking(*d.scans[a0].truth, use_compass);
  const double t0 = d.scans[a0].t;
  double scan_cpu = 0.0;
  const double p0 = processCpuSeconds();
  pm::test::replay(
      d, d.items, d.first_item[a0], loc, use_compass,
      [&](const pm::test::Item& it, const pm::localize::LocalizerStep& s) {
        o.cpu.add(scan_cpu);
        const Judged j = judge(d, it, s);
        o.lost += s.state == pm::localize::LocalizerState::kLost;
        o.no_pose += !s.pose_valid;
        o.wrong += j.wrong;
        o.max_dist_m = std::max(o.max_dist_m, j.dist_m);
        o.max_dth_deg = std::max(o.max_dth_deg, j.dth_deg);
        return it.t - t0 < run_s;
      },
      &scan_cpu);
  o.cpu.process = processCpuSeconds() - p0;
  return o;
}

void runCleanAll(const RadishData& d, const std::vector<SpliceScans>& splices, bool use_compass,
                 const Options& o) {
  int lost = 0, wrong = 0, runs_lost = 0;
  double max_dist = 0.0, max_dth = 0.0;
  std::vector<double> cpu_mean, proc_mean;
  const double run_s = pm::test::SpliceRules{}.lead_s + o.after_s;
  for (const SpliceScans& s : splices) {
    const CleanOutcome c = runClean(d, s.a0, use_compass, run_s);
    lost += c.lost;
    runs_lost += c.lost > 0;
    wrong += c.wrong;
    max_dist = std::max(max_dist, c.max_dist_m);
    max_dth = std::max(max_dth, c.max_dth_deg);
    cpu_mean.push_back(c.cpu.mean());
    proc_mean.push_back(c.cpu.processMean());
    if (!o.quiet) {
      std::printf("  %s %s clean from %5zu (%.0f s): %d LOST, %d steps without a pose, %d wrong "
                  "poses, largest error %.3f m %.2f deg; cpu %.3f ms (process %.3f ms)\n",
                  d.name.c_str(), use_compass ? "compass" : "none", s.a0, run_s, c.lost,
                  c.no_pose, c.wrong, c.max_dist_m, c.max_dth_deg, 1e3 * c.cpu.mean(),
                  1e3 * c.cpu.processMean());
    }
  }
  std::printf("%s, %s, clean: %zu runs of %.0f s, %d false LOST steps (in %d runs), %d wrong "
              "poses, largest error %.3f m, %.2f deg; CPU per scan mean %.3f ms (process %.3f "
              "ms)\n",
              d.name.c_str(), use_compass ? "reference compass" : "no compass", splices.size(),
              run_s, lost, runs_lost, wrong, max_dist, max_dth,
              1e3 * pm::evaluation::quantile(cpu_mean, 0.5),
              1e3 * pm::evaluation::quantile(proc_mean, 0.5));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const std::string dir = PM_SHARED_DATASETS "/radish/";
  try {
    for (const std::string& log : o.logs) {
      const RadishData d = pm::test::loadRadish(dir, log, o.config);
      const std::vector<SpliceScans> splices = splicesFor(d, o);
      printSplices(d, splices);
      for (const bool c : o.compass) (o.clean ? runCleanAll : runKidnaps)(d, splices, c, o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kidnap_times: %s\n", e.what());
    return 1;
  }
  return 0;
}
