#pragma once
// A live 3D lidar through MRPT's own Velodyne driver (mrpt::hwdrivers::CVelodyneScanner:
// VLP-16, HDL-32, HDL-64 over UDP port 2368, or a Wireshark pcap file played back; Debian's
// MRPT is linked with libpcap), configured by the same INI section MRPT's rawlog-grabber
// reads ("driver = CVelodyneScanner" plus model, device_ip, calibration_file, pcap_input,
// pcap_read_once, pcap_read_fast, pcap_read_full_scan_delay_ms, pos_packets_min_period,
// pos_packets_timing_timeout, pose_x..pose_roll), like pm/devices/mrpt_laser.hpp.
//
// The driver runs in a worker thread: it must be called at the packet rate (754 data
// packets a second for a VLP-16; each call waits up to 1 ms per socket) and a pcap
// playback sleeps pcap_read_full_scan_delay_ms after each turn, neither of which pm-robot's
// cycle may do. Each complete turn (CObservationVelodyneScan) is turned into a PointSweep
// by the rawlog path's own conversion (mrpt_io::toPointSweep: MRPT's generatePointCloud
// with per-point timestamps) in that thread.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pm/sensors/lidar3d.hpp"

namespace pm::devices {

// The drivers the lidar section's `driver` key accepts.
const std::vector<std::string>& supportedLidarDrivers();

class MrptVelodyne {
 public:
  // Reads [section] of ini_path with MRPT's config reader and the driver's own
  // loadConfig. Throws io::ConfigError naming the file and section (missing file or
  // section, missing or unsupported driver, a value the driver rejects, a pcap_input
  // that is not a readable file).
  MrptVelodyne(const std::string& ini_path, const std::string& section);
  ~MrptVelodyne();  // stops the worker (at most one pcap turn delay)
  MrptVelodyne(const MrptVelodyne&) = delete;
  MrptVelodyne& operator=(const MrptVelodyne&) = delete;

  // initialize() (binds the UDP ports, or opens the pcap file) and starts the worker.
  // Throws std::runtime_error with the driver's message.
  void open();
  // False before open() and once the driver stopped (a device error, or the end of a
  // pcap_input played with pcap_read_once); poll() then says why, once.
  bool isOpen() const;
  // Whether the driver reads pcap_input rather than the network.
  bool fromPcap() const { return !pcap_input_.empty(); }
  // The turns completed since the last call, oldest first, each stamped at its last
  // point (MRPT stamps a turn at its first packet; the dt_s are shifted to match, so they
  // are <= 0 as the simulator's and the rawlog's). Throws std::runtime_error once when the
  // driver stopped since the last call.
  std::vector<sensors::PointSweep> poll();
  // Live turns dropped because the loop did not take them in time (a queue of
  // kMaxQueued; a pcap playback waits instead).
  std::size_t dropped() const;
  static constexpr std::size_t kMaxQueued = 32;

  const std::string& driver() const { return driver_; }
  const std::string& section() const { return section_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string section_, driver_, pcap_input_;
};

// A PointSweep as MRPT stamps it (at its first packet, dt_s >= 0) restamped at its last
// point (dt_s <= 0); a sweep without per-point times is returned as it is.
sensors::PointSweep stampAtLastPoint(sensors::PointSweep sweep);

}  // namespace pm::devices
