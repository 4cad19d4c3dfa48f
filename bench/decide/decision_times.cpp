// Decision times of Initial Position Computation on the Radish logs: for each log and
// compass mode, global localisation from N start scans spread over the log (the dataset
// test's starts: libs/localize/tests/radish_harness.hpp, spreadStarts), no start pose, until
// a decision or --max-log-s of log time. Prints one line per start and a summary per log
// and mode: correct / wrong / undecided, log time to the decision (median, share within
// 15 s, max) and the CPU it took (median, max). docs/global-localisation.md quotes it.
//
//   nice -n 10 build/bench/decide/decision_times [--log intel|fr079|both]
//       [--compass with|none|both] [--starts 50] [--max-log-s 60] [--config INI] [--quiet]
//       [--trace]
//
// --config replaces configs/radish.ini (its [global] and [lost] are the rules measured).
//
// --trace: no decision at all (h_score out of reach, the margin rule off); every cycle's
// margin view (GlobalCycle::margin: the best windowed cost against the next) is recorded
// against the reference for --max-log-s, and the margin rule is replayed on the traces
// for a few margin_ratio x margin_min_time_s: when it would have chosen, and whether that
// hypothesis was the right place (within 0.3 m and 10 deg; wrong: farther than 1 m or
// 20 deg; near: between). Also the lowest ratio a wrong best reached from min_time on in
// the whole trace, and before the replayed decision ("closest wrong before"): how near a
// wrong pair came to the margin. Then the margin held (GlobalParams::margin_hold_s) is
// replayed beside the margin rule (0.25 from 2 s) for hold times 1-4 s x hold ratios
// 0.35-0.7: the same best, within the ratio and the inlier gate, in every cycle for the
// hold time (docs/global-localisation.md, "The margin held").
// Exit 0 when it ran; the figures are for reading, nothing is asserted here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "radish_harness.hpp"

namespace {

struct Options {
  std::vector<std::string> logs = {"intel", "fr079"};
  std::vector<bool> compass = {true, false};
  int starts = 50;
  double max_log_s = 60.0;
  std::string config = PM_SOURCE_DIR "/configs/radish.ini";
  bool quiet = false;
  bool trace = false;
};

const pm::bench::BenchArgs kArgs("decision_times",
    "decision_times [--log intel|fr079|both] [--compass with|none|both]\n"
    "       [--starts N] [--max-log-s S] [--config INI] [--quiet] [--trace]");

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
    if (a == "--log") {
      o.logs = kArgs.oneOrBoth(a, v, "intel", "fr079");
    } else if (a == "--compass") {
      o.compass = kArgs.compassModes(a, v);
    } else if (a == "--starts") {
      o.starts = static_cast<int>(kArgs.number(a, v, 1, 1000));
    } else if (a == "--max-log-s") {
      o.max_log_s = kArgs.number(a, v, 1, 3600);
    } else if (a == "--config") {
      o.config = v;
    } else {
      kArgs.fail("unknown option " + a);
    }
  }
  return o;
}

// One thread: the CPU measured is the calling thread's, and the decisions are the same
// bit for bit whatever the count (libs/global/tests/threads_test.cpp).
pm::global::GlobalParams oneThread(const pm::test::RadishData& d) {
  pm::global::GlobalParams gp = d.config.localizer.global;
  gp.threads = 1;
  return gp;
}

void run(const pm::test::RadishData& d, bool use_compass, const Options& o) {
  using pm::evaluation::quantile;
  const std::vector<std::size_t> starts = pm::test::spreadStarts(d, o.starts, o.max_log_s);
  std::size_t correct = 0, wrong = 0, none = 0, within15 = 0;
  std::vector<double> log_s, cpu_s;
  for (const std::size_t s : starts) {
    const pm::test::StartOutcome r =
        pm::test::runGlobalFrom(d, s, use_compass, oneThread(d), o.max_log_s);
    if (r.decided) {
      (r.correct ? correct : wrong) += 1;
      log_s.push_back(r.log_time_s);
      cpu_s.push_back(r.cpu_s);
      within15 += r.log_time_s <= 15.0;
    } else {
      ++none;
    }
    if (!o.quiet) {
      std::printf("  %s %s start %5zu: %-11s %6.3f m %6.2f deg  log %5.1f s  cpu %.3f s\n",
                  d.name.c_str(), use_compass ? "compass" : "none", s,
                  r.decided ? (r.correct ? "correct" : "WRONG") : "undecided", r.position_error_m,
                  r.heading_error_deg, r.log_time_s, r.cpu_s);
    }
  }
  const double n = static_cast<double>(starts.size());
  std::printf(
      "%s, %s: %zu starts: %zu correct, %zu wrong, %zu undecided; log time median %.1f s, "
      "%.0f %% within 15 s, max %.1f s; CPU median %.3f s, max %.3f s\n",
      d.name.c_str(), use_compass ? "reference compass" : "no compass", starts.size(), correct,
      wrong, none, quantile(log_s, 0.5), 100.0 * static_cast<double>(within15) / n,
      quantile(log_s, 1.0), quantile(cpu_s, 0.5), quantile(cpu_s, 1.0));
  std::fflush(stdout);
}

// One cycle of a trace: log time since the start, the margin view, and how far its best
// was from the reference.
struct TracePoint {
  double t = 0.0, ratio = 1.0, inlier = 0.0, dist_m = 0.0, dth_deg = 0.0;
  std::uint32_t best_id = 0;
};

std::vector<TracePoint> trace(const pm::test::RadishData& d, std::size_t start, bool use_compass,
                              double max_log_s) {
  pm::global::GlobalParams gp = oneThread(d);
  gp.margin_rule = false;
  gp.score_rule = true;
  gp.h_score = 1000000;  // never decides: the whole window is traced
  pm::localize::Localizer loc(d.map.field, d.map.occupancy, pm::test::localizerParams(d, gp));
  loc.startGlobal({}, use_compass);
  std::vector<TracePoint> out;
  const double t0 = d.scans[start].t;
  pm::test::replay(d, d.items, d.first_item[start], loc, use_compass,
                   [&](const pm::test::Item& it, const pm::localize::LocalizerStep& step) {
                     if (step.global && step.global->margin && step.global->attempt == 0) {
                       const auto& m = *step.global->margin;
                       TracePoint p;
                       p.t = it.t - t0;
                       p.ratio = m.ratio;
                       p.inlier = m.inlier_fraction;
                       p.best_id = m.best_id;
                       pm::test::poseError(d.scans[it.scan], m.best_pose, &p.dist_m, &p.dth_deg);
                       out.push_back(p);
                     }
                     return it.t - t0 < max_log_s;
                   });
  return out;
}

bool wrongPlace(const TracePoint& p) { return p.dist_m > 1.0 || p.dth_deg > 20.0; }
bool rightPlace(const TracePoint& p) { return p.dist_m <= 0.3 && p.dth_deg <= 10.0; }

// The decisions a replayed rule made over the traces (nullptr: none within the trace).
struct ReplayTally {
  std::size_t right = 0, near = 0, wrong = 0, none = 0, within15 = 0;
  std::vector<double> when;
  void add(const TracePoint* dec) {
    if (!dec) {
      ++none;
      return;
    }
    when.push_back(dec->t);
    within15 += dec->t <= 15.0;
    (rightPlace(*dec) ? right : (wrongPlace(*dec) ? wrong : near)) += 1;
  }
  std::string summary() const {
    using pm::evaluation::quantile;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%zu right, %zu near, %zu WRONG, %zu undecided; median %.1f s, %zu within 15 s, "
                  "max %.1f s",
                  right, near, wrong, none, quantile(when, 0.5), within15, quantile(when, 1.0));
    return buf;
  }
};

// The margin rule replayed on the traces for a grid of its two parameters.
void replayRule(const std::vector<std::vector<TracePoint>>& traces, double min_inlier,
                const std::string& what) {
  for (const double min_time : {1.0, 2.0, 3.0, 4.0}) {
    double lowest_wrong = INFINITY;
    for (const std::vector<TracePoint>& tr : traces) {
      for (const TracePoint& p : tr) {
        if (wrongPlace(p) && p.inlier >= min_inlier && p.t >= min_time) {
          lowest_wrong = std::min(lowest_wrong, p.ratio);
        }
      }
    }
    std::printf("%s: from %.0f s on, the lowest ratio a wrong best reached: %.3f\n", what.c_str(),
                min_time, lowest_wrong);
    for (const double ratio : {0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5}) {
      ReplayTally tally;
      double closest = INFINITY;  // the lowest ratio of a wrong best before the decision
      for (const std::vector<TracePoint>& tr : traces) {
        const auto it = std::find_if(tr.begin(), tr.end(), [&](const TracePoint& p) {
          return p.t >= min_time && p.ratio <= ratio && p.inlier >= min_inlier;
        });
        for (auto p = tr.begin(); p != it; ++p) {
          if (wrongPlace(*p) && p->inlier >= min_inlier && p->t >= min_time) {
            closest = std::min(closest, p->ratio);
          }
        }
        tally.add(it == tr.end() ? nullptr : &*it);
      }
      std::printf("%s: min_time %.0f s ratio %.2f: %s; closest wrong before %.3f\n", what.c_str(),
                  min_time, ratio, tally.summary().c_str(), closest);
    }
  }
}

// The margin held replayed: the first cycle where the margin rule (0.25 from 2 s) chooses or
// the same best has stayed within `ratio` (and the inlier gate) for `hold` s.
void replayHeld(const std::vector<std::vector<TracePoint>>& traces, double min_inlier,
                const std::string& what) {
  for (const double hold : {1.0, 2.0, 3.0, 4.0}) {
    for (const double ratio : {0.35, 0.4, 0.5, 0.6, 0.7}) {
      ReplayTally tally;
      for (const std::vector<TracePoint>& tr : traces) {
        std::size_t run_from = 0;  // the first cycle of the current run of the same best
        const TracePoint* dec = nullptr;
        for (std::size_t i = 0; i < tr.size(); ++i) {
          const TracePoint& p = tr[i];
          if (p.t < 2.0 || p.ratio > ratio || p.inlier < min_inlier) {
            run_from = i + 1;
            continue;
          }
          if (i > 0 && tr[i - 1].best_id != p.best_id) run_from = i;
          if (p.ratio <= 0.25 || p.t - tr[run_from].t >= hold) {
            dec = &p;
            break;
          }
        }
        tally.add(dec);
      }
      std::printf("%s: held %.0f s ratio %.2f: %s\n", what.c_str(), hold, ratio,
                  tally.summary().c_str());
    }
  }
}

void runTrace(const pm::test::RadishData& d, bool use_compass, const Options& o) {
  const std::vector<std::size_t> starts = pm::test::spreadStarts(d, o.starts, o.max_log_s);
  std::vector<std::vector<TracePoint>> traces;
  const double gate = d.config.localizer.global.score_min_inlier_fraction;
  for (const std::size_t s : starts) {
    traces.push_back(trace(d, s, use_compass, o.max_log_s));
    TracePoint low;
    low.ratio = INFINITY;
    for (const TracePoint& p : traces.back()) {
      if (wrongPlace(p) && p.inlier >= gate && p.ratio < low.ratio) low = p;
    }
    if (!o.quiet) {
      std::printf("  %s start %5zu: lowest ratio of a wrong best %.3f at %.1f s (%.2f m, %.1f "
                  "deg)\n",
                  d.name.c_str(), s, low.ratio, low.t, low.dist_m, low.dth_deg);
    }
  }
  const std::string what = d.name + (use_compass ? " compass" : " none");
  replayRule(traces, gate, what);
  replayHeld(traces, gate, what);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const std::string dir = PM_SHARED_DATASETS "/radish/";
  try {
    for (const std::string& log : o.logs) {
      const pm::test::RadishData d = pm::test::loadRadish(dir, log, o.config);
      for (const bool c : o.compass) (o.trace ? runTrace : run)(d, c, o);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "decision_times: %s\n", e.what());
    return 1;
  }
  return 0;
}
