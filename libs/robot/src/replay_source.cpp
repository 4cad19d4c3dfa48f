#include "pm/robot/replay_source.hpp"

namespace pm::robot {

std::vector<ReplayEvent> injectFaults(const std::vector<ReplayEvent>& events,
                                      const ReplaySourceParams& p) {
  if (events.empty()) return events;
  const double t0 = events.front().t;
  std::vector<ReplayEvent> out;
  out.reserve(events.size());
  bool jumped = false;
  Pose2D odo_before_jump, odo_after_jump;
  bool have_before = false, have_after = false;
  for (const ReplayEvent& e : events) {
    const double rel = e.t - t0;
    if (p.kidnap_at_s >= 0 && rel >= p.kidnap_at_s && rel < p.kidnap_at_s + p.kidnap_skip_s) {
      continue;  // the skipped span
    }
    ReplayEvent r = e;
    if (p.kidnap_at_s >= 0 && rel >= p.kidnap_at_s + p.kidnap_skip_s) {
      jumped = true;
      r.t -= p.kidnap_skip_s;
      r.t_logger -= p.kidnap_skip_s;
      r.scan.t -= p.kidnap_skip_s;
      r.scan.t_logger -= p.kidnap_skip_s;
    }
    if (r.type == ReplayEvent::Type::kOdometry) {
      if (!jumped) {
        odo_before_jump = r.odometry;
        have_before = true;
      } else {
        // Odometry carries on from where it was: the increments after the jump are applied
        // to the last pose before it, as a wheel encoder that never saw the robot carried.
        if (!have_after) {
          odo_after_jump = r.odometry;
          have_after = true;
        }
        if (have_before) r.odometry = compose(odo_before_jump, between(odo_after_jump, r.odometry));
      }
    }
    if (r.type == ReplayEvent::Type::kScan && p.laser_gap_start_s >= 0) {
      const double rr = r.t - t0;
      const bool after_start = rr >= p.laser_gap_start_s;
      const bool before_end = p.laser_gap_duration_s < 0 || rr < p.laser_gap_start_s + p.laser_gap_duration_s;
      if (after_start && before_end) continue;  // the laser is silent; odometry is not
    }
    out.push_back(std::move(r));
  }
  return out;
}

ReplaySource::ReplaySource(std::vector<ReplayEvent> events, double speed)
    : events_(std::move(events)), speed_(speed) {
  if (!events_.empty()) t0_ = events_.front().t;
}

double ReplaySource::logTime(Clock::time_point now) const {
  if (!started_) return t0_;
  return t0_ + speed_ * std::chrono::duration<double>(now - start_).count();
}

std::vector<ReplayEvent> ReplaySource::due(Clock::time_point now) {
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  const double t = logTime(now);
  std::vector<ReplayEvent> out;
  // File order is kept (the logs' timestamps jitter backwards a little, replay.hpp): an
  // event waits for the ones before it.
  while (next_ < events_.size() && events_[next_].t <= t) out.push_back(events_[next_++]);
  return out;
}

}  // namespace pm::robot
