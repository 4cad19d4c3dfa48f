#include "loop_sources.hpp"

#include <ostream>
#include <sstream>

#include "pm/common/pose.hpp"

namespace pm::robot {

void DropLog::note(const std::string& where, const std::string& why) {
  ++n_;
  if (n_ <= 5 || n_ % 1000 == 0) {
    err_ << "pm-robot: dropped input from " << where << " (" << n_ << " so far): " << why << "\n";
  }
}

std::string countersText(const InputCounters& c) {
  std::ostringstream o;
  o << "received " << c.received << ", accepted " << c.accepted << ", dropped " << c.dropped()
    << " (garbage " << c.garbage << ", malformed " << c.malformed << ", oversized " << c.oversized
    << ", replayed " << c.replayed << ")";
  if (c.resynchronised > 0) o << ", sender restarts accepted " << c.resynchronised;
  return o.str();
}

std::size_t drainUdp(devices::UdpReceiver& rx, InputFilter& filter, std::size_t max_datagrams,
                     const MessageSink& sink, DropLog& drops) {
  std::size_t n = 0;
  while (n < max_datagrams) {
    std::optional<std::string> d = rx.receive(kMaxInputBytes);
    if (!d) break;
    ++n;
    std::string why;
    if (auto m = filter.accept(*d, &why)) {
      sink(*m);
    } else {
      drops.note("UDP", why);
    }
  }
  return n;
}

void SerialOdometry::reopenIfDue(SteadyClock::time_point now, std::ostream& err) {
  if (port_ && port_->failed()) {
    err << "pm-robot: " << p_.device << " failed (unplugged?); reopening every "
        << p_.reopen_interval_s << " s\n";
    port_.reset();
    last_try_ = now;
  }
  if (port_ || (last_try_ && now - *last_try_ < std::chrono::duration<double>(p_.reopen_interval_s))) {
    return;
  }
  last_try_ = now;
  try {
    port_ = std::make_unique<devices::SerialPort>(p_.device, p_.baud);
    lines_ = devices::LineSplitter(kMaxInputBytes);
    err << "pm-robot: " << p_.device << " open\n";
    reported_ = false;
  } catch (const std::exception& e) {
    if (!reported_) err << "pm-robot: " << e.what() << " (retrying every " << p_.reopen_interval_s << " s)\n";
    reported_ = true;
  }
}

void SerialOdometry::poll(SteadyClock::time_point now, const MessageSink& sink, DropLog& drops,
                          std::ostream& err) {
  reopenIfDue(now, err);
  if (!port_) return;
  lines_.feed(port_->readAvailable());
  while (auto line = lines_.next()) {
    std::string why;
    if (auto m = filter_.accept(*line, &why)) {
      sink(*m);
    } else {
      drops.note(p_.device, why);
    }
  }
}

namespace {

// Opens a closed MRPT device when its reopen interval is up (at once the first time),
// saying so on err either way.
template <class Device>
void openIfDue(Device& d, const char* what, std::optional<SteadyClock::time_point>& last_try,
               double interval_s, SteadyClock::time_point now, std::ostream& err) {
  if (d.isOpen() || (last_try && now - *last_try < std::chrono::duration<double>(interval_s))) return;
  last_try = now;
  try {
    d.open();
    err << "pm-robot: " << what << " [" << d.section() << "] " << d.driver() << " open\n";
  } catch (const std::exception& e) {
    err << "pm-robot: " << e.what() << " (retrying every " << interval_s << " s)\n";
  }
}

}  // namespace

std::vector<sensors::LaserScan> LiveLaser::poll(SteadyClock::time_point now, std::ostream& err) {
  openIfDue(laser_, "laser", last_try_, reopen_interval_s_, now, err);
  try {
    return laser_.poll();
  } catch (const std::exception& e) {
    err << "pm-robot: laser failed: " << e.what() << "; reopening\n";
    return {};
  }
}

std::vector<sensors::PointSweep> LiveLidar::poll(SteadyClock::time_point now, std::ostream& err) {
  if (!ended_) openIfDue(lidar_, "lidar", last_try_, reopen_interval_s_, now, err);
  try {
    return lidar_.poll();
  } catch (const std::exception& e) {
    ended_ = lidar_.fromPcap();
    err << "pm-robot: lidar: " << e.what() << (ended_ ? " (the pcap file is played)\n" : "; reopening\n");
    return {};
  }
}

ServoTilt::ServoTilt(const DynamixelParams& p)
    : p_(p),
      port_(p.device, p.baud),
      sweep_(devices::dynamixel::SweepParams{p.sweep_min_deg, p.sweep_max_deg, p.speed_rpm, 1.0}) {}

void ServoTilt::poll(double now_s, std::ostream& err) {
  const std::string bytes = port_.readAvailable();
  parser_.feed(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  const auto id = static_cast<std::uint8_t>(p_.id);
  while (auto st = parser_.next()) {
    std::string why;
    if (const auto ps = devices::dynamixel::decodePositionSpeed(*st, id, &why)) {
      history_.add(now_s, ps->position_deg);
      last_ = std::make_pair(now_s, ps->position_deg);
      if (auto goal = sweep_.update(id, ps->position_deg)) write(*goal, err);
    } else if (why != problem_) {
      err << "pm-robot: servo status not used: " << why << "\n";
    }
    problem_ = why;
  }
  write(devices::dynamixel::readPositionSpeedPacket(id), err);
}

void ServoTilt::write(const std::vector<std::uint8_t>& packet, std::ostream& err) {
  if (!port_.write(packet)) err << "pm-robot: servo: " << port_.lastError() << "\n";
}

std::optional<double> ServoTilt::tiltAt(double t_s) const {
  std::optional<double> deg = history_.at(t_s);
  if (!deg && last_ && t_s >= last_->first && t_s - last_->first <= kMaxAge_s) deg = last_->second;
  if (!deg) return std::nullopt;
  return deg2rad(*deg - p_.level_deg);
}

}  // namespace pm::robot
