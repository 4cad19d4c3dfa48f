#pragma once
// A recorded log played as if its sensors were live: events come out when their log time
// is due on the monotonic clock, at real time or a speed factor. Test aids (off unless
// set) make the faults real sensors have: the laser stopping for a while or for good
// (odometry keeps coming), and a kidnapping (the log jumps ahead while the odometry
// carries on smoothly, so only the scans say the robot is elsewhere).

#include <chrono>
#include <cstddef>
#include <vector>

#include "pm/replay/replay.hpp"

namespace pm::robot {

using ReplayEvent = replay::ReplayEvent;
using ReplayLog = replay::ReplayLog;

// [replay] section.
struct ReplaySourceParams {
  std::string log;            // MRPT .rawlog or CARMEN .clf/.log (optionally .gz/.bz2)
  double speed = 1.0;         // log seconds per wall second (10 = ten times real time)
  bool exit_at_end = true;    // stop pm-robot when the log is played
  // Fault injection (log seconds after the first event); duration < 0 = never back.
  double laser_gap_start_s = -1.0;  // < 0: no gap
  double laser_gap_duration_s = 2.0;
  double kidnap_at_s = -1.0;        // < 0: no kidnapping
  double kidnap_skip_s = 0.0;       // how much of the log is skipped at the jump
};

// Times are the events' t (what outputs and the Localizer use; CARMEN: ipc_ts), so the
// replay clock and the health checks share one clock with the published poses.
// Applies the fault injections to the events (pure; the times of the events after a
// kidnapping are shifted back by the skipped span so the log time runs on).
std::vector<ReplayEvent> injectFaults(const std::vector<ReplayEvent>& events,
                                      const ReplaySourceParams& params);

class ReplaySource {
 public:
  using Clock = std::chrono::steady_clock;
  ReplaySource(std::vector<ReplayEvent> events, double speed);
  // The events due by `now` (the first call starts the clock).
  std::vector<ReplayEvent> due(Clock::time_point now);
  // Log time that corresponds to `now`: the source clock the health checks use.
  double logTime(Clock::time_point now) const;
  bool finished() const { return next_ >= events_.size(); }
  std::size_t size() const { return events_.size(); }

 private:
  std::vector<ReplayEvent> events_;
  double speed_;
  std::size_t next_ = 0;
  bool started_ = false;
  Clock::time_point start_;
  double t0_ = 0.0;
};

}  // namespace pm::robot
