#include "pm/io/tum.hpp"

#include <cmath>
#include <cstdio>

#include "pm/io/compressed.hpp"
#include "pm/io/error.hpp"
#include "pm/io/number.hpp"
#include "pm/io/text.hpp"

namespace pm::io {

std::vector<TumPose> parseTum(const std::string& text, const std::string& name) {
  static const char* kFields[] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  std::vector<TumPose> poses;
  std::vector<std::string_view> tok;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  std::string_view line;
  while (io::nextLine(text, pos, line)) {
    ++line_no;
    const std::string_view body = io::trim(line);
    if (body.empty() || body.front() == '#') continue;
    io::splitWhitespace(body, tok);
    if (tok.size() != 8) {
      throw InputError(name, std::to_string(line_no),
                       "expected 8 fields 't x y z qx qy qz qw', got " +
                           std::to_string(tok.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!io::parseFinite(tok[i], v[i])) {
        throw InputError(name, std::to_string(line_no),
                         std::string("field ") + kFields[i] + " is " + io::quoted(tok[i]) +
                             ": expected a finite number");
      }
    }
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (norm < 1e-9) {
      throw InputError(name, std::to_string(line_no),
                       "quaternion (qx qy qz qw) is zero: expected a unit quaternion");
    }
    TumPose p;
    p.t = v[0];
    p.pose.x = v[1];
    p.pose.y = v[2];
    // Yaw of the quaternion (Z-Y-X Euler); the scale cancels in atan2.
    p.pose.theta =
        pm::wrapAngle(std::atan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz));
    poses.push_back(p);
  }
  return poses;
}

std::vector<TumPose> readTum(const std::string& path) {
  return parseTum(readWholeFile(path), path);
}

std::string formatTumLine(const TumPose& p) {
  // %.6f keeps microseconds on CARMEN's ~1e9 s clocks; %.9f on the quaternion keeps the
  // heading to ~1e-9 rad.
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f 0 0 0 %.9f %.9f", p.t, p.pose.x, p.pose.y,
                std::sin(0.5 * p.pose.theta), std::cos(0.5 * p.pose.theta));
  return buf;
}

}  // namespace pm::io

namespace pm::io {

std::string formatTum(const std::vector<TumPose>& poses, const std::string& header) {
  std::string out;
  if (!header.empty()) out += "# " + header + "\n";
  for (const TumPose& p : poses) out += formatTumLine(p) + "\n";
  return out;
}

}  // namespace pm::io
