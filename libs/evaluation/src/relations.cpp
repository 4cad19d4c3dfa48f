#include "pm/evaluation/relations.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/io/text.hpp"

namespace pm::evaluation {
namespace {

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / v.size();
}

// Population standard deviation (divides by n), two-pass.
double stddev(const std::vector<double>& v, double m) {
  double sq = 0.0;
  for (double x : v) sq += (x - m) * (x - m);
  return v.empty() ? 0.0 : std::sqrt(sq / v.size());
}

}  // namespace

std::vector<Relation> parseRelations(const std::string& text, const std::string& name) {
  static const char* kFields[] = {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"};
  std::vector<Relation> out;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    std::vector<std::string_view> tok;
    io::splitWhitespace(line, tok);
    if (tok.empty()) continue;
    const std::string place = "line " + std::to_string(line_no);
    if (tok.size() != 8) {
      throw io::InputError(
          name, place,
          "expected 8 fields 't1 t2 x y z roll pitch yaw', got " + std::to_string(tok.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!io::parseFinite(tok[i], v[i])) {
        throw io::InputError(name, place,
                             std::string("field ") + kFields[i] + " is '" + std::string(tok[i]) +
                                 "': expected a finite number");
      }
    }
    out.push_back({v[0], v[1], {v[2], v[3], wrapAngle(v[7])}});
  }
  return out;
}

std::vector<Relation> readRelations(const std::string& path) {
  return parseRelations(io::readWholeFile(path), path);
}

std::vector<Relation> relationsFromReference(const Reference& ref, std::size_t stride) {
  std::vector<Relation> out;
  stride = std::max<std::size_t>(1, stride);
  for (std::size_t i = 0; i + stride < ref.poses.size(); ++i) {
    const ReferencePose& a = ref.poses[i];
    const ReferencePose& b = ref.poses[i + stride];
    out.push_back({a.t, b.t, between(a.pose, b.pose), a.scan_id, b.scan_id});
  }
  return out;
}

RelationStats evaluateRelations(const std::vector<EstimatedPose>& est,
                                const std::vector<Relation>& relations, bool use_logger_time,
                                bool laser_poses, double tolerance_s) {
  const EstimateLookup lookup(est, use_logger_time, tolerance_s);
  const auto pose = [&](std::size_t i) {
    return laser_poses ? compose(est[i].pose, est[i].mount) : est[i].pose;
  };

  RelationStats s;
  for (const Relation& r : relations) {
    const std::size_t i1 = lookup.find(r.t1, r.scan_id1), i2 = lookup.find(r.t2, r.scan_id2);
    if (i1 == est.size() || i2 == est.size()) {
      ++s.unmatched;
      continue;
    }
    const Pose2D e = between(r.delta, between(pose(i1), pose(i2)));
    s.trans_error_m.push_back(std::hypot(e.x, e.y));
    s.rot_error_deg.push_back(std::abs(rad2deg(e.theta)));
  }
  s.n = s.trans_error_m.size();
  std::vector<double> trans_sq, rot_sq;
  for (double v : s.trans_error_m) trans_sq.push_back(v * v);
  for (double v : s.rot_error_deg) rot_sq.push_back(v * v);
  s.trans_mean_m = mean(s.trans_error_m);
  s.trans_std_m = stddev(s.trans_error_m, s.trans_mean_m);
  s.rot_mean_deg = mean(s.rot_error_deg);
  s.rot_std_deg = stddev(s.rot_error_deg, s.rot_mean_deg);
  s.trans_sq_mean_m2 = mean(trans_sq);
  s.trans_sq_std_m2 = stddev(trans_sq, s.trans_sq_mean_m2);
  s.rot_sq_mean_deg2 = mean(rot_sq);
  s.rot_sq_std_deg2 = stddev(rot_sq, s.rot_sq_mean_deg2);
  return s;
}

}  // namespace pm::evaluation
