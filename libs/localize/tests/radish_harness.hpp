#pragma once
// Global localisation on the Radish logs (Intel, FR079): the map built from the corrected
// log, the raw log replayed, the corrected keyframes as the reference (so "correct" means
// consistent with the SLAM solution the map is built from, not with the truth). Used by
// libs/localize/tests/radish_global_test.cpp.

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pm/localize/localizer.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/evaluation/reference_compass.hpp"
#include "pm/config/config.hpp"
#include "pm/evaluation/evaluate.hpp"
#include "pm/replay/replay.hpp"
#include "pm/mapbuild/build.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/sensors/laser_scan.hpp"

namespace pm::test {

inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One scan of the replayed log, with what the evaluation needs.
struct ScanRecord {
  std::size_t event = 0;  // index of the scan event in log.events
  double t = 0.0, t_logger = 0.0;
  Pose2D odometry;  // cumulative odometry at the scan
  Pose2D mount;
  PointCloud points;
  std::optional<Pose2D> truth;  // vehicle pose of the reference, carried by odometry
  double truth_gap_s = 0.0;     // time to the reference pose it was carried from
};

// One replay step: odometry, compass or a scan (by index into RadishData::scans).
struct Item {
  enum class Type { kOdometry, kCompass, kScan };
  Type type = Type::kScan;
  double t = 0.0;
  Pose2D odometry;
  double compass_rad = 0.0;
  std::size_t scan = 0;
};

struct RadishData {
  std::string name;
  mapfile::MapData map;
  config::LocalizeConfig config;
  replay::ReplayLog log;  // with reference-compass events
  evaluation::Reference reference;
  std::vector<ScanRecord> scans;
  std::vector<Item> items;              // the log in file order
  std::vector<std::size_t> first_item;  // per scan: the first item to replay from it
  std::size_t keyframes = 0, matched_keyframes = 0;
};

// The log's events as replay items, and a ScanRecord per scan (odometry, mount, points).
inline void readItems(RadishData& d) {
  Pose2D odo;
  std::size_t first = 0;
  for (std::size_t i = 0; i < d.log.events.size(); ++i) {
    const replay::ReplayEvent& e = d.log.events[i];
    Item item;
    item.t = e.t;
    if (e.type == replay::ReplayEvent::Type::kOdometry) {
      odo = e.odometry;
      item.type = Item::Type::kOdometry;
      item.odometry = e.odometry;
    } else if (e.type == replay::ReplayEvent::Type::kCompass) {
      item.type = Item::Type::kCompass;
      item.compass_rad = e.compass_heading_rad;
    } else {
      item.scan = d.scans.size();
      d.first_item.push_back(first);
      first = d.items.size() + 1;
    }
    d.items.push_back(item);
    if (e.type != replay::ReplayEvent::Type::kScan) continue;
    ScanRecord s;
    s.event = i;
    s.t = e.t;
    s.t_logger = e.t_logger;
    s.odometry = odo;
    s.mount = sensors::planarMount(e.scan);
    s.points = sensors::laserScanToPoints(e.scan, d.config.laser);
    d.scans.push_back(std::move(s));
  }
}

// The corrected keyframes, each with the raw scan it was made from.
struct Keyframes {
  std::vector<carmen::CarmenLaser> ref;  // every keyframe, by logger time
  std::vector<double> t;             // the matched ones: logger time of their scan,
  std::vector<std::size_t> k;        // index into ref,
  std::vector<std::size_t> scan;     // and the scan
};

// Keyframe k <-> the raw scan it was made from. The corrected Intel log rounds logger
// times to 0.01 s while the raw log has bursts of scans 1 ms apart (buffered while the
// robot turns in place), so time alone is ambiguous: among the raw scans within 6 ms,
// the one whose ranges equal the keyframe's (evaluation::scanFingerprint, as
// pm-localize's own evaluation pairs them).
inline Keyframes matchKeyframes(const RadishData& d, const std::string& corrected) {
  Keyframes kf;
  const carmen::CarmenLog corr = carmen::readCarmenLog(corrected);
  for (const carmen::CarmenLaser& l : corr.lasers) {
    if (l.kind != carmen::CarmenLaser::Kind::kRawLaser) kf.ref.push_back(l);
  }
  std::stable_sort(kf.ref.begin(), kf.ref.end(),
                   [](const carmen::CarmenLaser& a, const carmen::CarmenLaser& b) {
                     return a.logger_ts < b.logger_ts;
                   });
  std::vector<double> scan_t(d.scans.size());
  std::vector<std::size_t> order(d.scans.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return d.scans[a].t_logger < d.scans[b].t_logger;
  });
  for (std::size_t i = 0; i < order.size(); ++i) scan_t[i] = d.scans[order[i]].t_logger;
  for (std::size_t k = 0; k < kf.ref.size(); ++k) {
    auto it = std::lower_bound(scan_t.begin(), scan_t.end(), kf.ref[k].logger_ts - 0.006);
    const std::uint64_t id = evaluation::scanFingerprint(kf.ref[k].ranges);
    std::optional<std::size_t> same;
    for (; it != scan_t.end() && *it <= kf.ref[k].logger_ts + 0.006 && !same; ++it) {
      const std::size_t si = order[static_cast<std::size_t>(it - scan_t.begin())];
      if (evaluation::scanFingerprint(d.log.events[d.scans[si].event].scan.ranges) == id) {
        same = si;
      }
    }
    if (same) {
      kf.t.push_back(d.scans[*same].t_logger);
      kf.k.push_back(k);
      kf.scan.push_back(*same);
    }
  }
  return kf;
}

// Every scan's reference vehicle pose: the keyframes before and after it, each carried to
// the scan by the raw odometry (the keyframes are laser poses: through the mounting) and
// blended linearly in time, which spreads the odometry's drift between them evenly.
inline void carryTruth(RadishData& d, const Keyframes& kf) {
  const auto carried = [&](std::size_t j, const ScanRecord& s) {
    const ScanRecord& ks = d.scans[kf.scan[j]];
    return compose(compose(kf.ref[kf.k[j]].laser_pose, inverse(ks.mount)),
                   between(ks.odometry, s.odometry));
  };
  for (ScanRecord& s : d.scans) {
    if (kf.t.empty()) break;
    const auto it = std::upper_bound(kf.t.begin(), kf.t.end(), s.t_logger);
    const std::size_t j2 = static_cast<std::size_t>(it - kf.t.begin());
    if (j2 == 0 || j2 == kf.t.size()) {
      const std::size_t j = j2 == 0 ? 0 : kf.t.size() - 1;
      s.truth = carried(j, s);
      s.truth_gap_s = std::abs(kf.t[j] - s.t_logger);
      continue;
    }
    const std::size_t j1 = j2 - 1;
    const Pose2D a = carried(j1, s), b = carried(j2, s);
    const double w = (s.t_logger - kf.t[j1]) / std::max(1e-9, kf.t[j2] - kf.t[j1]);
    s.truth = Pose2D{a.x + w * (b.x - a.x), a.y + w * (b.y - a.y),
                     wrapAngle(a.theta + w * wrapAngle(b.theta - a.theta))};
    s.truth_gap_s = std::min(s.t_logger - kf.t[j1], kf.t[j2] - s.t_logger);
  }
}

// The raw and the corrected log of "intel" or "fr079" in `dir` (the datasets' radish/).
struct RadishFiles {
  std::string raw, corrected;
};
inline RadishFiles radishFiles(const std::string& dir, const std::string& name) {
  const bool intel = name == "intel";
  return {dir + (intel ? "intel.clf.bz2" : "fr079.clf.bz2"),
          dir + (intel ? "intel-corrected.log.gz" : "freiburg-079-corrected.log.gz")};
}

// Builds the map from the corrected log (as pm-map-build does, 0.05 m), loads the raw log
// with `config` (configs/radish.ini unless given), makes the reference compass, and for
// every scan the reference vehicle pose (carryTruth).
inline RadishData loadRadish(const std::string& name, const std::string& raw,
                             const std::string& corrected,
                             const evaluation::ReferenceCompassParams& compass,
                             const std::string& config = PM_SOURCE_DIR "/configs/radish.ini") {
  RadishData d;
  d.name = name;
  mapbuild::BuildParams bp;
  bp.resolution_m = 0.05;
  d.map = mapbuild::buildMap(corrected, bp);
  d.config = config::loadLocalizeConfig(config);
  d.log = replay::loadReplayLog(raw, d.config.replay);
  d.reference = evaluation::loadReference(corrected);
  evaluation::insertCompassEvents(d.log,
                                     evaluation::referenceCompass(d.log, d.reference, compass));
  readItems(d);
  const Keyframes kf = matchKeyframes(d, corrected);
  d.matched_keyframes = kf.k.size();
  d.keyframes = kf.ref.size();
  carryTruth(d, kf);
  return d;
}

// The same for "intel" or "fr079" in `dir`, with the default reference compass (the
// benches' loading).
inline RadishData loadRadish(const std::string& dir, const std::string& name,
                             const std::string& config) {
  const RadishFiles f = radishFiles(dir, name);
  return loadRadish(name, f.raw, f.corrected, evaluation::ReferenceCompassParams{}, config);
}

struct StartOutcome {
  std::size_t start_scan = 0;
  bool decided = false;
  bool correct = false;
  double position_error_m = 0.0, heading_error_deg = 0.0;
  double log_time_s = 0.0;  // start to decision (or to giving up)
  double cpu_s = 0.0;
  double max_cycle_cpu_s = 0.0;  // the most expensive single cycle
  std::size_t hypotheses = 0;    // laid at the first cycle
  int attempts = 0;
  int survivors = 0;
  double inlier_fraction = 0.0;  // of the decision
  std::size_t decision_scan = 0;
  std::string note;  // the global localiser's notes, " | "-separated
};

// Errors of a vehicle pose against the reference at a scan, compared in the laser frame
// (the corrected logs hold laser poses).
inline void poseError(const ScanRecord& s, const Pose2D& vehicle, double* dist_m,
                      double* heading_deg) {
  const Pose2D est = compose(vehicle, s.mount);
  const Pose2D ref = compose(*s.truth, s.mount);
  *dist_m = std::hypot(est.x - ref.x, est.y - ref.y);
  *heading_deg = std::abs(rad2deg(wrapAngle(est.theta - ref.theta)));
}

// Replays items[from..] into a Localizer; `step` sees every scan's result and returns
// false to stop. *scan_cpu_s, if given, holds the CPU time of the last addScan.
template <class StepFn>
void replay(const RadishData& d, const std::vector<Item>& items, std::size_t from,
            localize::Localizer& loc, bool use_compass, StepFn step, double* scan_cpu_s = nullptr) {
  for (std::size_t i = from; i < items.size(); ++i) {
    const Item& it = items[i];
    if (it.type == Item::Type::kOdometry) {
      loc.addOdometry(it.t, it.odometry);
    } else if (it.type == Item::Type::kCompass) {
      if (use_compass) loc.addCompass(it.t, it.compass_rad);
    } else {
      const double c0 = threadCpuSeconds();
      const localize::LocalizerStep s = loc.addScan(it.t, d.scans[it.scan].points);
      if (scan_cpu_s) *scan_cpu_s = threadCpuSeconds() - c0;
      if (!step(it, s)) return;
    }
  }
}

inline localize::LocalizerParams localizerParams(const RadishData& d,
                                                   const global::GlobalParams& gp) {
  localize::LocalizerParams p;
  p.tracking = d.config.localizer.tracking;
  p.global = gp;
  return p;
}

// Global localisation from `start` with no initial pose, until a decision or max_log_s.
// Correct = within tol_m / tol_deg of the reference.
inline StartOutcome runGlobalFrom(const RadishData& d, std::size_t start, bool use_compass,
                                  const global::GlobalParams& gp, double max_log_s,
                                  double tol_m = 0.3, double tol_deg = 10.0) {
  localize::Localizer loc(d.map.field, d.map.occupancy, localizerParams(d, gp));
  StartOutcome o;
  o.start_scan = start;
  const double t0 = d.scans[start].t;
  const double cpu0 = threadCpuSeconds();
  loc.startGlobal({}, use_compass);
  double cycle_cpu = 0.0;
  replay(
      d, d.items, d.first_item[start], loc, use_compass,
      [&](const Item& it, const localize::LocalizerStep& step) {
        o.log_time_s = it.t - t0;
        o.max_cycle_cpu_s = std::max(o.max_cycle_cpu_s, cycle_cpu);
        if (step.global) {
          const global::GlobalCycle& g = *step.global;
          if (g.restarted && !o.hypotheses) o.hypotheses = g.live + g.killed + g.merged;
          if (!g.note.empty()) o.note += (o.note.empty() ? "" : " | ") + g.note;
          o.attempts = g.attempt + 1;
        }
        if (step.state == localize::LocalizerState::kTracking) {
          o.decided = true;
          o.decision_scan = it.scan;
          o.survivors = step.global->decision->survivors;
          o.inlier_fraction = step.global->decision->inlier_fraction;
          poseError(d.scans[it.scan], step.estimate.pose, &o.position_error_m,
                    &o.heading_error_deg);
          o.correct = o.position_error_m <= tol_m && o.heading_error_deg <= tol_deg;
          return false;
        }
        return o.log_time_s < max_log_s;
      },
      &cycle_cpu);
  o.cpu_s = threadCpuSeconds() - cpu0;
  return o;
}

// Whether the robot is under way at scan i: its odometry travels at least min_motion_m in
// the next window_s of log.
inline bool underWay(const RadishData& d, std::size_t i, double min_motion_m = 0.3,
                     double window_s = 3.0) {
  std::size_t j = i;
  while (j + 1 < d.scans.size() && d.scans[j].t - d.scans[i].t < window_s) ++j;
  const Pose2D& a = d.scans[i].odometry;
  const Pose2D& b = d.scans[j].odometry;
  return std::hypot(b.x - a.x, b.y - a.y) >= min_motion_m;
}

// `n` start scans spread evenly over the log (leaving max_log_s at the end), each moved
// forward to the first scan where the robot is under way: the method needs motion
// (METHOD §4: the robot moves while the hypotheses are tracked).
inline std::vector<std::size_t> spreadStarts(const RadishData& d, int n, double max_log_s,
                                             double min_motion_m = 0.3, double window_s = 3.0) {
  std::vector<std::size_t> out;
  std::size_t last = d.scans.size();
  while (last > 0 && d.scans.back().t - d.scans[last - 1].t < max_log_s) --last;
  for (int k = 0; k < n; ++k) {
    std::size_t i = static_cast<std::size_t>((k + 0.5) * last / n);
    while (i < last && !underWay(d, i, min_motion_m, window_s)) ++i;
    if (i < last) out.push_back(i);
  }
  return out;
}

// The kidnapped robot: items from scan a0 up to scan a1 (exclusive), then from scan b0
// on, with part two's times shifted to follow part one (one scan period later) and its
// odometry re-based so that it continues part one's without a jump.
inline std::vector<Item> splice(const RadishData& d, std::size_t a0, std::size_t a1,
                                std::size_t b0) {
  std::vector<Item> out(d.items.begin() + static_cast<std::ptrdiff_t>(d.first_item[a0]),
                        d.items.begin() + static_cast<std::ptrdiff_t>(d.first_item[a1]));
  const double period = d.scans[a1].t - d.scans[a1 - 1].t;
  const double shift = d.scans[a1 - 1].t + std::max(period, 0.05) - d.scans[b0].t;
  const Pose2D odo_a = d.scans[a1 - 1].odometry, odo_b = d.scans[b0].odometry;
  for (std::size_t i = d.first_item[b0]; i < d.items.size(); ++i) {
    Item it = d.items[i];
    it.t += shift;
    if (it.type == Item::Type::kOdometry) it.odometry = compose(odo_a, between(odo_b, it.odometry));
    out.push_back(it);
  }
  return out;
}

// A kidnap (splice): tracked from scan a0 up to a1 (exclusive), carried to b0.
struct SpliceScans {
  std::size_t a0 = 0, a1 = 0, b0 = 0;
};

// What spreadSplices asks of a splice (the "carry the robot elsewhere").
struct SpliceRules {
  double lead_s = 30.0;       // of log tracked before the jump (a0 -> a1)
  double after_s = 60.0;      // of log left after a1 and after b0
  double min_jump_m = 10.0;   // between the reference poses at a1 - 1 and b0
  double min_apart_m = 5.0;   // between b0's place and every other splice's b0
  double min_motion_m = 0.3;  // underWay at a1 and b0 (spreadStarts' motion test)
  double window_s = 3.0;
};

// The first scan at or after log time t (scans are in file order, times non-decreasing
// up to the log's jitter).
inline std::size_t firstScanAt(const RadishData& d, double t) {
  std::size_t i = 0;
  while (i < d.scans.size() && d.scans[i].t < t) ++i;
  return i;
}

// Whether b is a usable landing scan for a jump from before a1 (the rules), its place
// apart from the landings already chosen.
inline bool goodLanding(const RadishData& d, std::size_t a1, std::size_t b, const SpliceRules& r,
                        const std::vector<SpliceScans>& chosen) {
  if (!d.scans[b].truth || !underWay(d, b, r.min_motion_m, r.window_s)) return false;
  const Pose2D& from = *d.scans[a1 - 1].truth;
  const Pose2D& to = *d.scans[b].truth;
  if (std::hypot(to.x - from.x, to.y - from.y) <= r.min_jump_m) return false;
  for (const SpliceScans& c : chosen) {
    const Pose2D& o = *d.scans[c.b0].truth;
    if (std::hypot(to.x - o.x, to.y - o.y) < r.min_apart_m) return false;
  }
  return true;
}

// `n` kidnaps spread over the log, deterministic (no randomness): the k-th jump a1 sits at
// (k + 0.5) / n of the scans that have lead_s of log before them and after_s after, moved
// forward to where the robot is under way; a0 is lead_s of log before it. Its landing b0
// is looked for from half a log further on (wrapping round), moved forward to the first
// scan under way, more than min_jump_m from the pose left and at least min_apart_m from
// every earlier landing, with after_s of log after it. A splice with no such landing is
// left out (fewer than n returned).
inline std::vector<SpliceScans> spreadSplices(const RadishData& d, int n,
                                              const SpliceRules& r = SpliceRules{}) {
  std::vector<SpliceScans> out;
  if (d.scans.empty() || n <= 0) return out;
  const std::size_t first = std::max<std::size_t>(1, firstScanAt(d, d.scans.front().t + r.lead_s));
  std::size_t last = d.scans.size();  // scans from here on have less than after_s after them
  while (last > 0 && d.scans.back().t - d.scans[last - 1].t < r.after_s) --last;
  if (last <= first) return out;
  const std::size_t span = last - first;
  for (int k = 0; k < n; ++k) {
    SpliceScans s;
    s.a1 = first + static_cast<std::size_t>((k + 0.5) * static_cast<double>(span) / n);
    while (s.a1 < last && !(underWay(d, s.a1, r.min_motion_m, r.window_s) &&
                            d.scans[s.a1 - 1].truth)) {
      ++s.a1;
    }
    if (s.a1 >= last) continue;
    s.a0 = s.a1;
    while (s.a0 > 0 && d.scans[s.a1].t - d.scans[s.a0].t < r.lead_s) --s.a0;
    if (!d.scans[s.a0].truth) continue;
    const std::size_t b_start = (s.a1 + last / 2) % last;
    bool found = false;
    for (std::size_t m = 0; m < last && !found; ++m) {
      s.b0 = (b_start + m) % last;
      found = goodLanding(d, s.a1, s.b0, r, out);
    }
    if (found) out.push_back(s);
  }
  return out;
}

// The log time of the jump in splice(d, a0, a1, b0): its first scan after part one (b0's;
// b0 may also lie in part one).
inline double spliceTime(const RadishData& d, const std::vector<Item>& items, std::size_t a0,
                         std::size_t a1) {
  for (std::size_t i = d.first_item[a1] - d.first_item[a0]; i < items.size(); ++i) {
    if (items[i].type == Item::Type::kScan) return items[i].t;
  }
  return items.empty() ? 0.0 : items.back().t;
}

}  // namespace pm::test
