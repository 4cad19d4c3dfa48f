#pragma once
// TUM trajectory files: "t x y z qx qy qz qw" per line, '#' comments.

#include <string>
#include <vector>

#include "pm/common/pose.hpp"

namespace pm::io {

struct TumPose {
  double t = 0.0;
  pm::Pose2D pose;
};

// 2D pose = (x, y, yaw of the quaternion). Bad rows -> InputError with the line.
std::vector<TumPose> readTum(const std::string& path);
std::vector<TumPose> parseTum(const std::string& text, const std::string& name);

// "t x y 0 0 0 qz qw", no newline: t, x, y with %.6f (CARMEN times are ~1e9 s, so
// microseconds survive), qz, qw with %.9f.
std::string formatTumLine(const TumPose& pose);

// A whole file: an optional "# ..." header line, then one formatTumLine per pose.
std::string formatTum(const std::vector<TumPose>& poses, const std::string& header = "");

}  // namespace pm::io
