#pragma once
// The sources pm-robot's loop polls, one small class each: odometry/compass lines over UDP
// (a bounded drain per cycle) and a serial port (reopened when it fails), the live MRPT
// laser (reopened when it fails or a Hokuyo is plugged in), the live 3D lidar (MRPT's
// Velodyne driver), the tilting laser's servo (sweep and tilt history). Private to
// libs/robot.

#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pm/devices/dynamixel.hpp"
#include "pm/devices/mrpt_laser.hpp"
#include "pm/devices/mrpt_velodyne.hpp"
#include "pm/devices/serial.hpp"
#include "pm/devices/udp.hpp"
#include "pm/robot/input_message.hpp"
#include "pm/robot/robot_config.hpp"

namespace pm::robot {

using SteadyClock = std::chrono::steady_clock;
using MessageSink = std::function<void(const InputMessage&)>;

// Messages about dropped input, limited so a flood of garbage does not flood the log.
class DropLog {
 public:
  explicit DropLog(std::ostream& err) : err_(err) {}
  void note(const std::string& where, const std::string& why);

 private:
  std::ostream& err_;
  std::size_t n_ = 0;
};

std::string countersText(const InputCounters& c);

// Takes at most `max_datagrams` waiting datagrams through the filter into `sink`; the
// rest stay queued for the next cycle. Returns how many were taken.
std::size_t drainUdp(devices::UdpReceiver& rx, InputFilter& filter, std::size_t max_datagrams,
                     const MessageSink& sink, DropLog& drops);

// [odometry_serial]: opened in the loop and reopened every reopen_interval_s after a
// failure (a robot often boots before its USB adapters are ready).
class SerialOdometry {
 public:
  explicit SerialOdometry(const OdometrySerialParams& p) : p_(p), lines_(kMaxInputBytes) {}
  void poll(SteadyClock::time_point now, const MessageSink& sink, DropLog& drops, std::ostream& err);
  const InputCounters& counters() const { return filter_.counters(); }

 private:
  void reopenIfDue(SteadyClock::time_point now, std::ostream& err);

  OdometrySerialParams p_;
  std::unique_ptr<devices::SerialPort> port_;
  devices::LineSplitter lines_;
  InputFilter filter_;
  std::optional<SteadyClock::time_point> last_try_;
  bool reported_ = false;
};

// [laser_source]: the MRPT driver, opened in the loop and reopened after a failure.
class LiveLaser {
 public:
  LiveLaser(const std::string& ini, const LaserSourceParams& p)
      : laser_(ini, p.section), reopen_interval_s_(p.reopen_interval_s) {}
  // A Hokuyo was plugged in: reopen at the next poll.
  void reopenSoon() { last_try_.reset(); }
  // The scans the driver made this cycle (none while it is closed).
  std::vector<sensors::LaserScan> poll(SteadyClock::time_point now, std::ostream& err);

 private:
  devices::MrptLaser laser_;
  double reopen_interval_s_;
  std::optional<SteadyClock::time_point> last_try_;
};

// [lidar_source]: MRPT's Velodyne driver (its own worker thread), opened in the loop and
// reopened after a failure; a pcap file played once is not reopened at its end.
class LiveLidar {
 public:
  LiveLidar(const std::string& ini, const LaserSourceParams& p)
      : lidar_(ini, p.section), reopen_interval_s_(p.reopen_interval_s) {}
  // The turns completed since the last call (none while it is closed).
  std::vector<sensors::PointSweep> poll(SteadyClock::time_point now, std::ostream& err);
  std::size_t dropped() const { return lidar_.dropped(); }

 private:
  devices::MrptVelodyne lidar_;
  double reopen_interval_s_;
  std::optional<SteadyClock::time_point> last_try_;
  bool ended_ = false;  // the pcap file was played to its end
};

// [dynamixel]: the tilting laser's servo, swept between its ends; its present position is
// read every cycle and stamped on the source clock.
class ServoTilt {
 public:
  explicit ServoTilt(const DynamixelParams& p);
  // Reads the statuses that came, steers the sweep, asks for the next status; a status
  // that is not a reading (another id, an error bit) and a failed write are said on err
  // (a status problem once per change, not at every status).
  void poll(double now_s, std::ostream& err);
  // Live tilt (docs/robot.md): the servo position interpolated at the scan's stamp
  // between the readings around it, else the newest reading when it is at most
  // kMaxAge_s older than the scan; the tilt is the position minus level_deg (radians).
  std::optional<double> tiltAt(double t_s) const;
  static constexpr double kMaxAge_s = 0.2;

 private:
  DynamixelParams p_;
  devices::SerialPort port_;
  devices::dynamixel::Sweep sweep_;
  devices::dynamixel::StatusParser parser_;
  devices::dynamixel::TiltHistory history_;
  std::optional<std::pair<double, double>> last_;  // (t_s, deg): the newest reading
  std::string problem_;  // why the last status was not a reading ("" when it was)
  void write(const std::vector<std::uint8_t>& packet, std::ostream& err);
};

}  // namespace pm::robot
