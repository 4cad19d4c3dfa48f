#include "pm/devices/mrpt_laser.hpp"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/hwdrivers/CGenericSensor.h>
#include <mrpt/hwdrivers/CHokuyoURG.h>
#include <mrpt/hwdrivers/CLMS100eth.h>
#include <mrpt/hwdrivers/CSickLaserSerial.h>
#include <mrpt/obs/CObservation2DRangeScan.h>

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

std::string driverList() {
  std::string s;
  for (const std::string& d : supportedLaserDrivers()) s += (s.empty() ? "" : ", ") + d;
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
  // Explicit construction instead of MRPT's by-name registry: only these three are
  // accepted, and no static-registration order matters.
  if (name == "CHokuyoURG") return std::make_shared<mrpt::hwdrivers::CHokuyoURG>();
  if (name == "CSickLaserSerial") return std::make_shared<mrpt::hwdrivers::CSickLaserSerial>();
  if (name == "CLMS100Eth") return std::make_shared<mrpt::hwdrivers::CLMS100Eth>();
  return nullptr;
}

}  // namespace

MrptLaser::MrptLaser(const std::string& ini_path, const std::string& section)
    : impl_(std::make_unique<Impl>()), ini_path_(ini_path), section_(section) {
  if (!std::ifstream(ini_path)) throw io::ConfigError(ini_path, "", "cannot open the file");
  mrpt::config::CConfigFile cfg(ini_path);
  if (!cfg.sectionExists(section)) {
    throw io::ConfigError(ini_path, "[" + section + "]",
                          "no such section (the laser section, as MRPT's rawlog-grabber has it)");
  }
  driver_ = cfg.read_string(section, "driver", "");
  if (driver_.empty()) {
    throw io::ConfigError(ini_path, "[" + section + "] driver",
                          "missing; one of " + driverList());
  }
  impl_->sensor = makeDriver(driver_);
  if (!impl_->sensor) {
    throw io::ConfigError(ini_path, "[" + section + "] driver",
                          "'" + driver_ + "' is not supported; one of " + driverList());
  }
  try {
    impl_->sensor->loadConfig(cfg, section);
  } catch (const std::exception& e) {
    throw io::ConfigError(ini_path, "[" + section + "]",
                          driver_ + " rejects the section: " + firstLines(e.what()));
  }
}

MrptLaser::~MrptLaser() = default;

void MrptLaser::open() {
  try {
    impl_->sensor->initialize();
    open_ = true;
  } catch (const std::exception& e) {
    open_ = false;
    throw std::runtime_error("[" + section_ + "] " + driver_ + " cannot start: " + firstLines(e.what()));
  }
}

std::vector<sensors::LaserScan> MrptLaser::poll() {
  std::vector<sensors::LaserScan> out;
  if (!open_) return out;
  try {
    impl_->sensor->doProcess();
  } catch (const std::exception& e) {
    open_ = false;
    throw std::runtime_error("[" + section_ + "] " + driver_ + ": " + firstLines(e.what()));
  }
  mrpt::hwdrivers::CGenericSensor::TListObservations obs;
  impl_->sensor->getObservations(obs);
  for (const auto& [t, o] : obs) {
    const auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(o);
    if (scan) out.push_back(mrpt_io::toLaserScan(*scan));
  }
  return out;
}

}  // namespace pm::devices
