#pragma once
// A live 2D laser through MRPT's own drivers (mrpt::hwdrivers): CHokuyoURG (URG-04LX over
// USB-serial or Ethernet), CSickLaserSerial and CLMS100Eth (SICK), configured by the same
// INI section MRPT's rawlog-grabber reads ("driver = CHokuyoURG" plus the driver's keys),
// so a team's grabber config works unchanged. MRPT stays behind this header.

#include <memory>
#include <string>
#include <vector>

#include "pm/sensors/laser_scan.hpp"

namespace pm::devices {

// The drivers pm-robot accepts in the laser section's `driver` key.
const std::vector<std::string>& supportedLaserDrivers();

class MrptLaser {
 public:
  // Reads [section] of ini_path with MRPT's config reader and the driver's own
  // loadConfig. Throws io::ConfigError naming the file and section for a missing file or
  // section, a missing or unsupported driver, or a value the driver rejects (MRPT's
  // message is kept).
  MrptLaser(const std::string& ini_path, const std::string& section);
  ~MrptLaser();
  MrptLaser(const MrptLaser&) = delete;
  MrptLaser& operator=(const MrptLaser&) = delete;

  // Connects to the device (initialize()). Throws std::runtime_error with the driver's
  // message when the device is absent or does not answer.
  void open();
  bool isOpen() const { return open_; }
  // Runs the driver once (doProcess) and returns the scans it produced, in the project's
  // LaserScan (timestamps: MRPT's, seconds since the Unix epoch). A driver error closes
  // the laser (isOpen() false) and is thrown; the caller reopens it later.
  std::vector<sensors::LaserScan> poll();
  const std::string& driver() const { return driver_; }
  const std::string& section() const { return section_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string ini_path_, section_, driver_;
  bool open_ = false;
};

}  // namespace pm::devices
