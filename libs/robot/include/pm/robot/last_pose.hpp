#pragma once
// The last pose pm-robot saves (atomically, at an interval and on exit) so that a restart
// resumes from it. A two-line text file:
//   pm-robot last pose v1
//   <t_s> <x_m> <y_m> <theta_rad> <var_x> <var_y> <var_theta>

#include <optional>
#include <string>

#include "pm/common/pose.hpp"

namespace pm::robot {

struct SavedPose {
  double t_s = 0.0;
  Pose2D pose;
  double var_x = 0.0, var_y = 0.0, var_theta = 0.0;
};

std::string formatSavedPose(const SavedPose& p);
// Throws io::InputError naming `file` and the line for anything but a valid file.
SavedPose parseSavedPose(const std::string& text, const std::string& file);

// Atomic write (pm::io::AtomicFile): the file is always the old or the new pose, whole.
void saveLastPose(const std::string& path, const SavedPose& p);
// std::nullopt when the file does not exist; InputError when it exists but is invalid.
std::optional<SavedPose> loadLastPose(const std::string& path);

}  // namespace pm::robot
