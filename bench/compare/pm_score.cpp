// pm_score: scores a trajectory of another localiser (MRPT's pf-localization, see
// scripts/compare-mrpt-pf.sh) with exactly the scorer pm-localize uses
// (pm::evaluation::compare), so both sides of docs/performance.md are judged alike.
//
//   pm_score --estimate EST.tum --log RAW.clf[.bz2] --reference CORRECTED.log[.gz]
//            [--summary OUT.ini] [--converged-below-m 1.0]
//
// Row k of EST.tum is the estimate after the k-th laser line (FLASER/RLASER) of RAW, in file
// order, whatever its t column says: carmen2rawlog stamps every observation with the
// conversion time, so the PF's own times cannot say which scan a row is, but the PF runs
// once per laser observation in file order. Each row then gets that line's logger time,
// scan fingerprint and laser mounting, as pm-localize's own estimates do.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "pm/cli/command_line.hpp"
#include "pm/common/pose.hpp"
#include "pm/io/atomic_file.hpp"
#include "pm/carmen/carmen.hpp"
#include "pm/io/tum.hpp"
#include "pm/evaluation/evaluate.hpp"

namespace {

constexpr const char* kUsage =
    "usage: pm_score --estimate EST.tum --log RAW.clf --reference CORRECTED.log\n"
    "                [--summary OUT.ini] [--converged-below-m M]\n"
    "Row k of EST.tum is the pose after the k-th FLASER/RLASER line of RAW.\n";

struct Options {
  std::string estimate, log, reference, summary;
  double converged_below_m = 1.0;
};

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

int run(const Options& o) {
  using pm::evaluation::EstimatedPose;
  const pm::carmen::CarmenLog raw = pm::carmen::readCarmenLog(o.log);
  std::vector<const pm::carmen::CarmenLaser*> lasers;
  for (const pm::carmen::CarmenLaser& l : raw.lasers) {
    if (l.kind == pm::carmen::CarmenLaser::Kind::kFront || l.kind == pm::carmen::CarmenLaser::Kind::kRear) {
      lasers.push_back(&l);
    }
  }
  const std::vector<pm::io::TumPose> rows = pm::io::readTum(o.estimate);
  if (rows.size() > lasers.size()) {
    std::cerr << "pm_score: " << o.estimate << " has " << rows.size() << " rows but " << o.log
              << " only " << lasers.size() << " laser lines\n";
    return 1;
  }
  std::vector<EstimatedPose> est;
  est.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const pm::carmen::CarmenLaser& l = *lasers[k];
    est.push_back({l.ipc_ts, l.logger_ts, rows[k].pose, pm::between(l.robot_pose, l.laser_pose),
                   pm::evaluation::scanFingerprint(l.ranges)});
  }
  const pm::evaluation::Reference ref = pm::evaluation::loadReference(o.reference);
  const pm::evaluation::Comparison c = pm::evaluation::compare(est, ref);

  // Global runs: the first matched reference pose after which the error never again exceeds
  // converged_below_m, and the errors from there on.
  std::size_t first = c.position_error_m.size();
  while (first > 0 && c.position_error_m[first - 1] <= o.converged_below_m) --first;
  const bool converged = first < c.position_error_m.size();
  const double t0 = ref.poses.empty() ? 0.0 : ref.poses.front().t;
  double converged_t = 0.0;
  if (converged) converged_t = est[c.estimate_index[first]].t_logger - t0;
  const pm::evaluation::ErrorStats after = pm::evaluation::errorStats(
      std::vector<double>(c.position_error_m.begin() + first, c.position_error_m.end()));

  std::cout << "pm_score: " << rows.size() << " estimates (" << lasers.size() << " laser lines in "
            << o.log << "), " << c.position.n << " reference poses matched, " << c.unmatched
            << " unmatched\n"
            << pm::evaluation::accuracyLines(c, "  ");
  if (converged) {
    std::cout << "  below " << o.converged_below_m << " m for good from reference pose " << first
              << " (" << fmt("%.1f", converged_t) << " s after the first): mean "
              << fmt("%.4f", after.mean) << ", max " << fmt("%.4f", after.max) << " m\n";
  } else {
    std::cout << "  the last error is above " << o.converged_below_m << " m: never converged\n";
  }
  if (!o.summary.empty()) {
    std::ostringstream ini;
    ini.precision(10);
    ini << "# pm_score summary (the [accuracy] keys of pm-localize --summary)\n[run]\nsteps = "
        << rows.size() << "\n\n"
        << pm::evaluation::accuracyIniSection(o.reference, c)
        << "\n[convergence]\nbelow_m = " << o.converged_below_m
        << "\nconverged = " << (converged ? "true" : "false") << "\nfrom_reference_pose = " << first
        << "\nafter_s = " << converged_t << "\nposition_mean_after_m = " << after.mean
        << "\nposition_max_after_m = " << after.max << "\n";
    pm::io::writeFileAtomically(o.summary, ini.str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool help = false;
  try {
    pm::cli::CommandLine cl;
    cl.flag("--help", &help, "-h")
        .option("--estimate", &o.estimate)
        .option("--log", &o.log)
        .option("--reference", &o.reference)
        .option("--summary", &o.summary)
        .option("--converged-below-m", [&o](const std::string& v) {
          o.converged_below_m = pm::cli::number("--converged-below-m", v);
          if (!(o.converged_below_m > 0)) {
            throw pm::cli::UsageError("--converged-below-m takes a distance > 0");
          }
        });
    cl.parse(argc, argv);
    if (!help && (o.estimate.empty() || o.log.empty() || o.reference.empty())) {
      throw pm::cli::UsageError("--estimate, --log and --reference are required");
    }
  } catch (const pm::cli::UsageError& e) {
    std::cerr << "pm_score: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (help) {
    std::cout << kUsage;
    return 0;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "pm_score: error: " << e.what() << "\n";
    return 1;
  }
}
