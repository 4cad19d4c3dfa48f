#pragma once
// The pm-robot INI file (docs/robot.md): pm-localize's stage sections ([laser],
// [tracking], [odometry], [match], [rprop], [global], [lost], [log]) plus pm-robot's
// own. Keys are the params-struct fields; unknown keys and sections are errors, except
// the MRPT sections named by [laser_source] section and [lidar_source] section, which are
// MRPT's (rawlog-grabber's keys, read by the driver).

#include <cstdint>
#include <map>
#include <string>

#include "pm/command/verifier.hpp"

#include "pm/config/config.hpp"
#include "pm/robot/exploration.hpp"
#include "pm/robot/replay_source.hpp"
#include "pm/robot/robot_core.hpp"

namespace pm::robot {

// [robot] section.
struct LoopParams {
  std::string map;            // .pmmap built by pm-map-build (relative to the config file)
  std::string source = "replay";  // replay | live
  double period_ms = 100.0;   // the cycle: 100 RobVigil, 40 MSL (10..1000)
  void validate() const;      // source one of replay, live; period_ms in [10, 1000]
};

// [udp_out] section: where poses go.
struct UdpOutParams {
  std::string address = "127.0.0.1";
  int port = 5600;
  std::string format = "binary";  // binary | json
  void validate() const;          // port in [1, 65535]; format one of binary, json
};

// [odometry_in] section: odometry/compass lines over UDP (pm/robot/input_message.hpp).
struct OdometryInParams {
  bool enabled = false;
  std::string address = "127.0.0.1";  // listen only here; 0.0.0.0 = every interface
  int port = 5601;
  void validate() const;  // port in [0, 65535] (0: any free port)
};

// [odometry_serial] section: the same lines over a serial port.
struct OdometrySerialParams {
  bool enabled = false;
  std::string device = "/dev/ttyUSB0";
  int baud = 115200;
  double reopen_interval_s = 2.0;  // a port that failed (unplugged) is reopened this often
  void validate() const;           // baud in [9600, 1000000]; reopen_interval_s [0.1, 3600]
};

// [laser_source] section (source = live): which MRPT grabber section is the laser. Also
// [lidar_source]: which one is the 3D lidar (driver = CVelodyneScanner), whose sweeps are
// the steps of the [lidar3d] stage.
struct LaserSourceParams {
  std::string section;  // e.g. LASER, velodyne; empty = no live laser / lidar
  double reopen_interval_s = 2.0;  // a device that failed is reopened this often
  void validate() const;           // reopen_interval_s in [0.1, 3600]
};

// [dynamixel] section: the tilting laser's servo (source = live).
struct DynamixelParams {
  bool enabled = false;
  std::string device = "/dev/ttyUSB0";
  int baud = 1000000;
  int id = 1;
  double sweep_min_deg = 120.0;
  double sweep_max_deg = 180.0;
  double speed_rpm = 10.0;
  // The servo position (deg) at which the laser is level: with [tilting_laser], a scan's
  // tilt is its servo position minus this (positive turns the laser's x axis down).
  double level_deg = 150.0;
  // baud [9600, 1000000], id [0, 253], the positions [0, 300] (the AX-12's range) with
  // sweep_min_deg < sweep_max_deg, speed_rpm [0.111, 114].
  void validate() const;
};

// [camera] section (source = live): OpenCV VideoCapture ("0", /dev/video0, a file).
struct CameraParams {
  bool enabled = false;
  std::string device = "0";
};

// [usb] section.
struct UsbParams {
  bool watch = true;  // enumerate at start and report hot-plug events
};

// [last_pose] section.
struct LastPoseParams {
  std::string file;          // empty: not saved, no resume
  double interval_s = 5.0;   // saved this often (wall clock) and on exit
  void validate() const;     // interval_s in [0.1, 86400]
};

// [output] section.
struct OutputParams {
  std::string jsonl;           // JSON-lines log of every published message; empty = none
  std::string session_rawlog;  // MRPT rawlog of everything received; empty = none
};

struct RobotConfig {
  std::string file;  // the INI path, for messages and relative paths
  config::LocalizeConfig localize;
  LoopParams loop;
  ReplaySourceParams replay;
  UdpOutParams udp_out;
  OdometryInParams odometry_in;
  OdometrySerialParams odometry_serial;
  LaserSourceParams laser_source;
  LaserSourceParams lidar_source;  // [lidar_source]
  DynamixelParams dynamixel;
  CameraParams camera;
  UsbParams usb;
  LastPoseParams last_pose;
  OutputParams output;
  HealthParams health;
  ExplorationParams exploration;
  // [command_in]: the command datagram (docs/robot.md, "Runtime commands"); a key is
  // required when it listens beyond loopback.
  command::CommandInputParams command_in;
  // [maps]: the site's maps by name (NAME = FILE.pmmap, relative to the config file), for
  // a SWITCH_MAP NAME command.
  std::map<std::string, std::string> site_maps;

  // Every section's validate() (a ParamError names the section), then what the sections
  // must say together: a live source needs its main sensor (a [laser_source] section, a
  // [lidar_source] section with [lidar3d], or the [camera] with [mirror]); a live tilting
  // laser needs its servo ([dynamixel]).
  // RobotLoop calls it when it opens; the loader before it returns.
  void validate() const;
};

// Throws io::ConfigError naming file, line, section, key and the allowed range.
RobotConfig loadRobotConfig(const std::string& path);

}  // namespace pm::robot
