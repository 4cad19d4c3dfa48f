#pragma once
// A live compass through MRPT's IMU drivers (mrpt::hwdrivers::CIMUXSens_MT4,
// CIMUIntersense), configured by the same INI section MRPT's rawlog-grabber reads, like
// pm/devices/mrpt_laser.hpp. Only the yaw is used: the heading for global localisation
// (METHOD §4-5).

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pm::devices {

const std::vector<std::string>& supportedImuDrivers();

class MrptImu {
 public:
  // Throws io::ConfigError naming the file and section (missing section, missing or
  // unsupported driver, a value the driver rejects).
  MrptImu(const std::string& ini_path, const std::string& section);
  ~MrptImu();
  MrptImu(const MrptImu&) = delete;
  MrptImu& operator=(const MrptImu&) = delete;

  // Throws std::runtime_error with the driver's message when the device is absent.
  void open();
  bool isOpen() const { return open_; }
  // (t in Unix seconds, yaw in rad) of every IMU observation with a yaw since the last
  // call. A driver error closes it and is thrown.
  std::vector<std::pair<double, double>> poll();
  const std::string& driver() const { return driver_; }
  const std::string& section() const { return section_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string section_, driver_;
  bool open_ = false;
};

}  // namespace pm::devices
