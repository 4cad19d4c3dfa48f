#pragma once
// The on-robot loop: one cycle per period on the monotonic clock; per cycle it takes what
// arrived (replayed log, live laser, odometry/compass over UDP or serial, USB hot-plug
// events), runs the Localizer on each scan, publishes a pose datagram per step (or one
// status datagram when no scan came), writes the JSON-lines log and the session rawlog,
// and saves the last pose. Stops on SIGINT/SIGTERM (or a request), prints statistics
// on exit and on SIGUSR1.

#include <atomic>
#include <iosfwd>
#include <optional>

#include "pm/robot/robot_config.hpp"

namespace pm::robot {

struct RunOptions {
  // Start pose: std::nullopt = the last saved pose if there is one, else global.
  std::optional<Pose2D> init;
  bool global = false;
  double duration_s = 0.0;  // > 0: stop after this long (wall clock)
  // Set from outside (a test, or the signal handler) to stop the loop.
  std::atomic<bool>* stop = nullptr;
  bool install_signal_handlers = true;
};

// 0 on a clean stop, 1 when it cannot start (a bad map, log, address or device).
int runRobot(const RobotConfig& config, const RunOptions& options, std::ostream& err);

}  // namespace pm::robot
