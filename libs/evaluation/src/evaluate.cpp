#include "pm/evaluation/evaluate.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <limits>
#include <unordered_map>

#include "pm/carmen/carmen.hpp"
#include "pm/io/error.hpp"
#include "pm/io/file_kind.hpp"
#include "pm/io/tum.hpp"

namespace pm::evaluation {

Reference loadReference(const std::string& path) {
  Reference ref;
  if (io::fileKind(path) == io::FileKind::kCarmenLog) {
    const carmen::CarmenLog log = carmen::readCarmenLog(path);
    if (!log.error.empty()) throw io::InputError(path, "", "reference log: " + log.error);
    for (const carmen::CarmenLaser& l : log.lasers) {
      ref.poses.push_back({l.logger_ts, l.laser_pose, scanFingerprint(l.ranges)});
    }
    ref.logger_time = true;
    ref.laser_poses = true;
  } else {
    for (const io::TumPose& p : io::readTum(path)) ref.poses.push_back({p.t, p.pose});
  }
  if (ref.poses.empty()) throw io::InputError(path, "", "reference holds no pose");
  std::stable_sort(ref.poses.begin(), ref.poses.end(),
                   [](const ReferencePose& a, const ReferencePose& b) { return a.t < b.t; });
  return ref;
}

std::uint64_t scanFingerprint(const std::vector<float>& ranges) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const float r : ranges) {
    const auto cm = static_cast<std::uint32_t>(std::isfinite(r) ? std::lround(r * 100.0) : -1);
    for (int b = 0; b < 4; ++b) {
      h ^= (cm >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  return h == 0 ? 1 : h;
}

namespace {
double quantileOfSorted(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
}  // namespace

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return quantileOfSorted(v, q);
}

ErrorStats errorStats(std::vector<double> v) {
  ErrorStats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0, sq = 0.0;
  for (double x : v) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / v.size();
  s.rmse = std::sqrt(sq / v.size());
  s.median = quantileOfSorted(v, 0.5);
  s.p90 = quantileOfSorted(v, 0.9);
  s.max = v.back();
  return s;
}

EstimateLookup::EstimateLookup(const std::vector<EstimatedPose>& estimates,
                               bool use_logger_time, double tolerance_s)
    : est_(&estimates), logger_(use_logger_time), tol_(tolerance_s), order_(estimates.size()) {
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(),
                   [&](std::size_t a, std::size_t b) { return time(a) < time(b); });
}

double EstimateLookup::time(std::size_t i) const {
  return logger_ ? (*est_)[i].t_logger : (*est_)[i].t;
}

std::size_t EstimateLookup::find(double t, std::uint64_t scan_id) const {
  auto it = std::lower_bound(order_.begin(), order_.end(), t - tol_,
                             [&](std::size_t i, double v) { return time(i) < v; });
  std::size_t best = est_->size();
  double best_dt = tol_;
  bool same_scan = false;
  for (; it != order_.end() && time(*it) <= t + tol_; ++it) {
    const double dt = std::abs(time(*it) - t);
    const bool same = scan_id != 0 && (*est_)[*it].scan_id == scan_id;
    if ((same && !same_scan) || (same == same_scan && dt <= best_dt)) {
      best_dt = dt;
      best = *it;
      same_scan = same;
    }
  }
  return best;
}

Comparison compare(const std::vector<EstimatedPose>& est, const Reference& ref,
                   double tolerance_s) {
  Comparison c;
  const EstimateLookup lookup(est, ref.logger_time, tolerance_s);
  // Fallback on scan content when the times cannot pair (a reference whose timestamps
  // are rounded, offset or missing): the estimate whose scan has the same ranges.
  std::unordered_multimap<std::uint64_t, std::size_t> by_scan;
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (est[i].scan_id != 0) by_scan.emplace(est[i].scan_id, i);
  }
  double travelled = 0.0;
  const ReferencePose* prev = nullptr;
  std::vector<double> nees, nees_position, nees_heading;
  for (const ReferencePose& r : ref.poses) {
    if (prev) travelled += std::hypot(r.pose.x - prev->pose.x, r.pose.y - prev->pose.y);
    prev = &r;
    std::size_t best = lookup.find(r.t, r.scan_id);
    if (best == est.size() && r.scan_id != 0) {
      // Several scans with the same ranges (a robot standing still): the nearest in time.
      const auto [lo, hi] = by_scan.equal_range(r.scan_id);
      double best_dt = std::numeric_limits<double>::infinity();
      for (auto it = lo; it != hi; ++it) {
        const double te = ref.logger_time ? est[it->second].t_logger : est[it->second].t;
        const double dt = std::abs(te - r.t);
        if (best == est.size() || dt < best_dt) {
          best = it->second;
          best_dt = dt;
        }
      }
      if (best != est.size()) ++c.by_scan_content;
    }
    if (best == est.size()) {
      ++c.unmatched;
      continue;
    }
    const Pose2D p = ref.laser_poses ? compose(est[best].pose, est[best].mount) : est[best].pose;
    c.estimate_index.push_back(best);
    c.position_error_m.push_back(std::hypot(p.x - r.pose.x, p.y - r.pose.y));
    c.heading_error_deg.push_back(std::abs(rad2deg(wrapAngle(p.theta - r.pose.theta))));
    c.distance_m.push_back(travelled);
    const Eigen::Matrix3d& P = est[best].covariance;
    if (P.determinant() > 0) {
      const Eigen::Vector3d e(p.x - r.pose.x, p.y - r.pose.y, wrapAngle(p.theta - r.pose.theta));
      nees.push_back(e.dot(P.inverse() * e));
      const Eigen::Vector2d exy = e.head<2>();
      nees_position.push_back(exy.dot(P.topLeftCorner<2, 2>().inverse() * exy));
      nees_heading.push_back(e.z() * e.z() / P(2, 2));
    }
  }
  c.nees = errorStats(nees);
  c.nees_position = errorStats(nees_position);
  c.nees_heading = errorStats(nees_heading);
  c.position = errorStats(c.position_error_m);
  c.heading = errorStats(c.heading_error_deg);
  return c;
}

std::string accuracyLines(const Comparison& c, const std::string& indent) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%sposition error [m]: mean %.4f, median %.4f, rmse %.4f, p90 %.4f, max %.4f\n"
                "%sheading error [deg]: mean %.3f, median %.3f, p90 %.3f, max %.3f\n",
                indent.c_str(), c.position.mean, c.position.median, c.position.rmse,
                c.position.p90, c.position.max, indent.c_str(), c.heading.mean, c.heading.median,
                c.heading.p90, c.heading.max);
  return buf;
}

std::string accuracyIniSection(const std::string& reference, const Comparison& c) {
  std::ostringstream ini;
  ini.precision(10);
  ini << "[accuracy]\nreference = " << reference << "\nmatched = " << c.position.n
      << "\nunmatched = " << c.unmatched << "\nposition_mean_m = " << c.position.mean
      << "\nposition_median_m = " << c.position.median
      << "\nposition_rmse_m = " << c.position.rmse << "\nposition_p90_m = " << c.position.p90
      << "\nposition_max_m = " << c.position.max << "\nheading_mean_deg = " << c.heading.mean
      << "\nheading_median_deg = " << c.heading.median
      << "\nheading_p90_deg = " << c.heading.p90 << "\nheading_max_deg = " << c.heading.max
      << "\nby_scan_content = " << c.by_scan_content << "\nnees_mean = " << c.nees.mean
      << "\nnees_median = " << c.nees.median << "\nnees_p90 = " << c.nees.p90
      << "\nnees_position_mean = " << c.nees_position.mean
      << "\nnees_position_median = " << c.nees_position.median
      << "\nnees_heading_mean = " << c.nees_heading.mean
      << "\nnees_heading_median = " << c.nees_heading.median << "\n";
  return ini.str();
}

}  // namespace pm::evaluation
