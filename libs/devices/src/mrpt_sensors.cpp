#include "pm/devices/mrpt_imu.hpp"
#include "pm/devices/mrpt_laser.hpp"
#include "pm/devices/mrpt_velodyne.hpp"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/hwdrivers/CGenericSensor.h>
#include <mrpt/hwdrivers/CHokuyoURG.h>
#include <mrpt/hwdrivers/CIMUIntersense.h>
#include <mrpt/hwdrivers/CIMUXSens_MT4.h>
#include <mrpt/hwdrivers/CLMS100eth.h>
#include <mrpt/hwdrivers/CSickLaserSerial.h>
#include <mrpt/hwdrivers/CVelodyneScanner.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationVelodyneScan.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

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
  if (name == "CVelodyneScanner") return std::make_shared<mrpt::hwdrivers::CVelodyneScanner>();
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

namespace pm::devices {

const std::vector<std::string>& supportedLidarDrivers() {
  static const std::vector<std::string> d = {"CVelodyneScanner"};
  return d;
}

sensors::PointSweep stampAtLastPoint(sensors::PointSweep sweep) {
  if (sweep.dt_s.empty()) return sweep;
  const float last = *std::max_element(sweep.dt_s.begin(), sweep.dt_s.end());
  sweep.t += static_cast<double>(last);
  for (float& dt : sweep.dt_s) dt -= last;
  return sweep;
}

// What the worker and the caller share; the worker only runs between open() and the
// destructor (or the driver's stop).
struct MrptVelodyne::Impl {
  std::shared_ptr<mrpt::hwdrivers::CVelodyneScanner> sensor;
  std::thread worker;
  std::atomic<bool> stop{false};
  mutable std::mutex m;
  std::condition_variable space;
  std::deque<sensors::PointSweep> queue;  // guarded by m, and the three below
  bool running = false;
  std::string stopped_why;  // pending until poll() says it
  std::size_t dropped = 0;

  void push(sensors::PointSweep s, bool wait_for_space);
  void run(const std::string& section, const std::string& driver, bool pcap);
  void join() {
    stop = true;
    space.notify_all();
    if (worker.joinable()) worker.join();
  }
};

void MrptVelodyne::Impl::push(sensors::PointSweep s, bool wait_for_space) {
  std::unique_lock<std::mutex> lock(m);
  if (wait_for_space) {
    space.wait(lock, [&] { return stop || queue.size() < kMaxQueued; });
  } else if (queue.size() >= kMaxQueued) {
    queue.pop_front();
    ++dropped;
  }
  queue.push_back(std::move(s));
}

// The driver's loop, as rawlog-grabber's sensor thread runs it: doProcess() as fast as it
// returns (it waits for the packets itself), each completed turn converted and queued.
void MrptVelodyne::Impl::run(const std::string& section, const std::string& driver, bool pcap) {
  while (!stop) {
    std::string why;
    mrpt::hwdrivers::CGenericSensor::TListObservations obs;
    bool ok = true;
    try {
      obs = processDriver(*sensor, section, driver, &ok);
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty() && sensor->getState() == mrpt::hwdrivers::CGenericSensor::ssError) {
      why = "[" + section + "] " + driver + " stopped: " +
            (pcap ? "the end of pcap_input (pcap_read_once) or a read error" : "a receive error");
    }
    for (const auto& [t, o] : obs) {
      const auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservationVelodyneScan>(o);
      if (!scan) continue;  // the position packets' CObservationGPS
      try {
        push(stampAtLastPoint(mrpt_io::toPointSweep(*scan)), pcap);
      } catch (const std::exception& e) {  // MRPT's decoder on a packet it cannot read
        why = "[" + section + "] " + driver + ": a turn MRPT cannot decode: " + firstLines(e.what());
      }
    }
    if (!why.empty()) {
      const std::lock_guard<std::mutex> lock(m);
      running = false;
      stopped_why = why;
      return;
    }
  }
  const std::lock_guard<std::mutex> lock(m);
  running = false;
}

MrptVelodyne::MrptVelodyne(const std::string& ini_path, const std::string& section)
    : impl_(std::make_unique<Impl>()), section_(section) {
  auto sensor = loadDriver(ini_path, section, supportedLidarDrivers(), "3D lidar", &driver_);
  impl_->sensor = std::dynamic_pointer_cast<mrpt::hwdrivers::CVelodyneScanner>(sensor);
  impl_->sensor->setPCAPVerbosity(false);  // pm-robot says what happens on stderr itself
  pcap_input_ = impl_->sensor->getPCAPInputFile();
  if (!pcap_input_.empty() && !std::ifstream(pcap_input_)) {
    throw io::ConfigError(ini_path, "[" + section + "] pcap_input",
                          "cannot open '" + pcap_input_ + "' (a pcap file of the lidar's packets)");
  }
}

MrptVelodyne::~MrptVelodyne() { impl_->join(); }

void MrptVelodyne::open() {
  if (isOpen()) return;
  impl_->join();  // a worker that stopped on its own has returned
  impl_->stop = false;
  bool started = false;
  startDriver(*impl_->sensor, section_, driver_, &started);
  {
    const std::lock_guard<std::mutex> lock(impl_->m);
    impl_->running = true;
    impl_->stopped_why.clear();
  }
  impl_->worker = std::thread([this] { impl_->run(section_, driver_, fromPcap()); });
}

bool MrptVelodyne::isOpen() const {
  const std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->running;
}

std::vector<sensors::PointSweep> MrptVelodyne::poll() {
  std::vector<sensors::PointSweep> out;
  std::string why;
  {
    const std::lock_guard<std::mutex> lock(impl_->m);
    out.assign(std::make_move_iterator(impl_->queue.begin()), std::make_move_iterator(impl_->queue.end()));
    impl_->queue.clear();
    if (out.empty()) std::swap(why, impl_->stopped_why);
  }
  impl_->space.notify_all();
  if (!why.empty()) throw std::runtime_error(why);
  return out;
}

std::size_t MrptVelodyne::dropped() const {
  const std::lock_guard<std::mutex> lock(impl_->m);
  return impl_->dropped;
}

}  // namespace pm::devices
