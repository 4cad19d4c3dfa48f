#include "pm/devices/mrpt_imu.hpp"
#include "pm/devices/mrpt_laser.hpp"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/hwdrivers/CGenericSensor.h>
#include <mrpt/hwdrivers/CHokuyoURG.h>
#include <mrpt/hwdrivers/CIMUIntersense.h>
#include <mrpt/hwdrivers/CIMUXSens_MT4.h>
#include <mrpt/hwdrivers/CLMS100eth.h>
#include <mrpt/hwdrivers/CSickLaserSerial.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_convert.hpp"

namespace pm::devices {

struct MrptLaser::Impl {
  mrpt::hwdrivers::CGenericSensor::Ptr sensor;
};

const std::vector<std::string>& supportedLaserDrivers() {
  static const std::vector<std::string> d = {"CHokuyoURG", "CSickLaserSerial", "CLMS100Eth"};
  return d;
}

namespace {

std::string driverList(const std::vector<std::string>& drivers) {
  std::string s;
  for (const std::string& d : drivers) s += (s.empty() ? "" : ", ") + d;
  return s;
}

// MRPT's messages carry a multi-line backtrace; the first line says what was wrong.
std::string firstLines(const std::string& what) {
  std::string out;
  std::size_t lines = 0, start = 0;
  while (start < what.size() && lines < 3) {
    const std::size_t nl = what.find('\n', start);
    std::string line = what.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    if (!line.empty()) {
      out += (out.empty() ? "" : " | ") + line;
      ++lines;
    }
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return out;
}

mrpt::hwdrivers::CGenericSensor::Ptr makeDriver(const std::string& name) {
  // Explicit construction instead of MRPT's by-name registry: only these are accepted,
  // and no static-registration order matters.
  if (name == "CHokuyoURG") return std::make_shared<mrpt::hwdrivers::CHokuyoURG>();
  if (name == "CSickLaserSerial") return std::make_shared<mrpt::hwdrivers::CSickLaserSerial>();
  if (name == "CLMS100Eth") return std::make_shared<mrpt::hwdrivers::CLMS100Eth>();
  if (name == "CIMUXSens_MT4") return std::make_shared<mrpt::hwdrivers::CIMUXSens_MT4>();
  if (name == "CIMUIntersense") return std::make_shared<mrpt::hwdrivers::CIMUIntersense>();
  return nullptr;
}

// The grabber section -> a configured (not opened) driver of one of `drivers`.
mrpt::hwdrivers::CGenericSensor::Ptr loadDriver(const std::string& ini_path, const std::string& section,
                                                const std::vector<std::string>& drivers,
                                                const char* what, std::string* driver) {
  if (!std::ifstream(ini_path)) throw io::ConfigError(ini_path, "", "cannot open the file");
  mrpt::config::CConfigFile cfg(ini_path);
  if (!cfg.sectionExists(section)) {
    throw io::ConfigError(ini_path, "[" + section + "]",
                          std::string("no such section (the ") + what +
                              " section, as MRPT's rawlog-grabber has it)");
  }
  *driver = cfg.read_string(section, "driver", "");
  if (driver->empty()) {
    throw io::ConfigError(ini_path, "[" + section + "] driver", "missing; one of " + driverList(drivers));
  }
  if (std::find(drivers.begin(), drivers.end(), *driver) == drivers.end()) {
    throw io::ConfigError(ini_path, "[" + section + "] driver",
                          "'" + *driver + "' is not supported; one of " + driverList(drivers));
  }
  mrpt::hwdrivers::CGenericSensor::Ptr sensor = makeDriver(*driver);
  try {
    sensor->loadConfig(cfg, section);
  } catch (const std::exception& e) {
    throw io::ConfigError(ini_path, "[" + section + "]",
                          *driver + " rejects the section: " + firstLines(e.what()));
  }
  return sensor;
}

// initialize() of an MRPT driver; `open` says whether it started. A failure names the
// config section and the driver.
void startDriver(mrpt::hwdrivers::CGenericSensor& sensor, const std::string& section,
                 const std::string& driver, bool* open) {
  try {
    sensor.initialize();
    *open = true;
  } catch (const std::exception& e) {
    *open = false;
    throw std::runtime_error("[" + section + "] " + driver + " cannot start: " + firstLines(e.what()));
  }
}

// One doProcess() of a started driver and what it observed; a failure closes it
// (`open` false, so the caller reopens it) and names the section and the driver.
mrpt::hwdrivers::CGenericSensor::TListObservations processDriver(
    mrpt::hwdrivers::CGenericSensor& sensor, const std::string& section, const std::string& driver,
    bool* open) {
  try {
    sensor.doProcess();
  } catch (const std::exception& e) {
    *open = false;
    throw std::runtime_error("[" + section + "] " + driver + ": " + firstLines(e.what()));
  }
  mrpt::hwdrivers::CGenericSensor::TListObservations obs;
  sensor.getObservations(obs);
  return obs;
}

}  // namespace

MrptLaser::MrptLaser(const std::string& ini_path, const std::string& section)
    : impl_(std::make_unique<Impl>()), ini_path_(ini_path), section_(section) {
  impl_->sensor = loadDriver(ini_path, section, supportedLaserDrivers(), "laser", &driver_);
}

MrptLaser::~MrptLaser() = default;

void MrptLaser::open() { startDriver(*impl_->sensor, section_, driver_, &open_); }

std::vector<sensors::LaserScan> MrptLaser::poll() {
  std::vector<sensors::LaserScan> out;
  if (!open_) return out;
  for (const auto& [t, o] : processDriver(*impl_->sensor, section_, driver_, &open_)) {
    const auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o);
    if (scan) out.push_back(mrpt_io::toLaserScan(*scan));
  }
  return out;
}

struct MrptImu::Impl {
  mrpt::hwdrivers::CGenericSensor::Ptr sensor;
};

const std::vector<std::string>& supportedImuDrivers() {
  static const std::vector<std::string> d = {"CIMUXSens_MT4", "CIMUIntersense"};
  return d;
}

MrptImu::MrptImu(const std::string& ini_path, const std::string& section)
    : impl_(std::make_unique<Impl>()), section_(section) {
  impl_->sensor = loadDriver(ini_path, section, supportedImuDrivers(), "compass", &driver_);
}

MrptImu::~MrptImu() = default;

void MrptImu::open() { startDriver(*impl_->sensor, section_, driver_, &open_); }

std::vector<std::pair<double, double>> MrptImu::poll() {
  std::vector<std::pair<double, double>> out;
  if (!open_) return out;
  for (const auto& [t, o] : processDriver(*impl_->sensor, section_, driver_, &open_)) {
    const auto imu = std::dynamic_pointer_cast<mrpt::obs::CObservationIMU>(o);
    if (imu && imu->has(mrpt::obs::IMU_YAW)) {
      out.emplace_back(mrpt::Clock::toDouble(imu->timestamp), imu->get(mrpt::obs::IMU_YAW));
    }
  }
  return out;
}

}  // namespace pm::devices
