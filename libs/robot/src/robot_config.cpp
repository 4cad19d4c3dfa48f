#include "pm/robot/robot_config.hpp"

#include <filesystem>

#include "pm/common/params.hpp"
#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"

namespace pm::robot {
namespace {

void checkOneOf(const char* key, const std::string& v, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw ParamError(key, "one of " + list, "'" + v + "'");
}

// A path in the file is relative to the file's folder.
void getPath(io::ConfigReader& r, const std::string& s, const std::string& k, std::string& v) {
  r.get(s, k, v);
  if (!v.empty() && std::filesystem::path(v).is_relative()) {
    v = (std::filesystem::path(r.document().name()).parent_path() / v).string();
  }
}

[[noreturn]] void fail(const io::ConfigReader& r, const std::string& s, const std::string& k,
                       const std::string& what) {
  const io::IniDocument::Entry* e = r.document().find(s, k);
  const io::IniDocument::Section* header = r.document().section(s);
  const std::string line = e ? std::to_string(e->line) : header ? std::to_string(header->line) : "";
  throw io::ConfigError(r.document().name(), line, "[" + s + "] " + k + ": " + what);
}

void readRobot(io::ConfigReader& r, RobotConfig& c) {
  getPath(r, "robot", "map", c.loop.map);
  r.get("robot", "source", c.loop.source);
  r.get("robot", "period_ms", c.loop.period_ms);
  r.validate("robot", [&] { c.loop.validate(); });
  ReplaySourceParams& p = c.replay;
  getPath(r, "replay", "log", p.log);
  r.get("replay", "speed", p.speed);
  r.get("replay", "exit_at_end", p.exit_at_end);
  r.get("replay", "laser_gap_start_s", p.laser_gap_start_s);
  r.get("replay", "laser_gap_duration_s", p.laser_gap_duration_s);
  r.get("replay", "kidnap_at_s", p.kidnap_at_s);
  r.get("replay", "kidnap_skip_s", p.kidnap_skip_s);
  r.validate("replay", [&] { p.validate(); });
}

void readInputsAndOutputs(io::ConfigReader& r, RobotConfig& c) {
  r.get("udp_out", "address", c.udp_out.address);
  r.get("udp_out", "port", c.udp_out.port);
  r.get("udp_out", "format", c.udp_out.format);
  r.validate("udp_out", [&] { c.udp_out.validate(); });
  r.get("odometry_in", "enabled", c.odometry_in.enabled);
  r.get("odometry_in", "address", c.odometry_in.address);
  r.get("odometry_in", "port", c.odometry_in.port);
  r.validate("odometry_in", [&] { c.odometry_in.validate(); });
  OdometrySerialParams& s = c.odometry_serial;
  r.get("odometry_serial", "enabled", s.enabled);
  r.get("odometry_serial", "device", s.device);
  r.get("odometry_serial", "baud", s.baud);
  r.get("odometry_serial", "reopen_interval_s", s.reopen_interval_s);
  r.validate("odometry_serial", [&] { s.validate(); });
  getPath(r, "last_pose", "file", c.last_pose.file);
  r.get("last_pose", "interval_s", c.last_pose.interval_s);
  r.validate("last_pose", [&] { c.last_pose.validate(); });
  getPath(r, "output", "jsonl", c.output.jsonl);
  getPath(r, "output", "session_rawlog", c.output.session_rawlog);
  command::CommandInputParams& k = c.command_in;
  r.get("command_in", "enabled", k.enabled);
  r.get("command_in", "address", k.address);
  r.get("command_in", "port", k.port);
  getPath(r, "command_in", "key_file", k.key_file);
  getPath(r, "command_in", "counter_file", k.counter_file);
  r.validate("command_in", [&] { k.validate(); });
  // Every key of [maps] is a map's name.
  if (const io::IniDocument::Section* maps = r.document().section("maps")) {
    for (const std::string& name : maps->keys) getPath(r, "maps", name, c.site_maps[name]);
  }
}

void readDevices(io::ConfigReader& r, RobotConfig& c) {
  r.get("laser_source", "section", c.laser_source.section);
  r.get("laser_source", "reopen_interval_s", c.laser_source.reopen_interval_s);
  r.validate("laser_source", [&] { c.laser_source.validate(); });
  if (!c.laser_source.section.empty()) r.allowSection(c.laser_source.section);
  r.get("lidar_source", "section", c.lidar_source.section);
  r.get("lidar_source", "reopen_interval_s", c.lidar_source.reopen_interval_s);
  r.validate("lidar_source", [&] { c.lidar_source.validate(); });
  if (!c.lidar_source.section.empty()) r.allowSection(c.lidar_source.section);
  DynamixelParams& d = c.dynamixel;
  r.get("dynamixel", "enabled", d.enabled);
  r.get("dynamixel", "device", d.device);
  r.get("dynamixel", "baud", d.baud);
  r.get("dynamixel", "id", d.id);
  r.get("dynamixel", "sweep_min_deg", d.sweep_min_deg);
  r.get("dynamixel", "sweep_max_deg", d.sweep_max_deg);
  r.get("dynamixel", "speed_rpm", d.speed_rpm);
  r.get("dynamixel", "level_deg", d.level_deg);
  r.validate("dynamixel", [&] { d.validate(); });
  r.get("camera", "enabled", c.camera.enabled);
  r.get("camera", "device", c.camera.device);
  r.get("usb", "watch", c.usb.watch);
}

void readHealthAndExploration(io::ConfigReader& r, RobotConfig& c) {
  r.get("health", "laser_timeout_s", c.health.laser_timeout_s);
  r.get("health", "laser_lost_s", c.health.laser_lost_s);
  r.validate("health", [&] { c.health.validate(); });
  ExplorationParams& e = c.exploration;
  r.get("exploration", "enabled", e.enabled);
  r.get("exploration", "forward_speed_mps", e.forward_speed_mps);
  // Degrees per second in the file (getDegrees takes keys ending in _deg only).
  double turn_deg_per_s = rad2deg(e.turn_speed_rad_s);
  r.get("exploration", "turn_speed_deg_per_s", turn_deg_per_s);
  e.turn_speed_rad_s = deg2rad(turn_deg_per_s);
  r.get("exploration", "obstacle_distance_m", e.obstacle_distance_m);
  r.get("exploration", "half_width_m", e.half_width_m);
  r.validate("exploration", [&] { e.validate(); });
}

}  // namespace

void LoopParams::validate() const {
  checkOneOf("source", source, {"replay", "live"});
  checkRange("period_ms", period_ms, 10.0, 1000.0);
}

void UdpOutParams::validate() const {
  checkRange("port", port, 1, 65535);
  checkOneOf("format", format, {"binary", "json"});
}

void OdometryInParams::validate() const { checkRange("port", port, 0, 65535); }

void OdometrySerialParams::validate() const {
  checkRange("baud", baud, 9600, 1000000);
  checkRange("reopen_interval_s", reopen_interval_s, 0.1, 3600.0);
}

void LaserSourceParams::validate() const {
  checkRange("reopen_interval_s", reopen_interval_s, 0.1, 3600.0);
}

void DynamixelParams::validate() const {
  checkRange("baud", baud, 9600, 1000000);
  checkRange("id", id, 0, 253);
  checkRange("sweep_min_deg", sweep_min_deg, 0.0, 300.0);
  checkRange("sweep_max_deg", sweep_max_deg, 0.0, 300.0);
  checkRange("speed_rpm", speed_rpm, 0.111, 114.0);
  checkRange("level_deg", level_deg, 0.0, 300.0);
  checkThat(sweep_min_deg < sweep_max_deg, "sweep_max_deg", "a value above sweep_min_deg");
}

void LastPoseParams::validate() const { checkRange("interval_s", interval_s, 0.1, 86400.0); }

void RobotConfig::validate() const {
  inSection("robot", [&] { loop.validate(); });
  inSection("replay", [&] { replay.validate(); });
  inSection("udp_out", [&] { udp_out.validate(); });
  inSection("odometry_in", [&] { odometry_in.validate(); });
  inSection("odometry_serial", [&] { odometry_serial.validate(); });
  inSection("laser_source", [&] { laser_source.validate(); });
  inSection("lidar_source", [&] { lidar_source.validate(); });
  inSection("dynamixel", [&] { dynamixel.validate(); });
  inSection("last_pose", [&] { last_pose.validate(); });
  inSection("health", [&] { health.validate(); });
  inSection("exploration", [&] { exploration.validate(); });
  inSection("command_in", [&] { command_in.validate(); });
  if (loop.source != "live") return;
  // A live run without its main sensor would run quietly with no step at all.
  const bool lidar_stage = localize.lidar && !localize.vision;
  if (lidar_stage && lidar_source.section.empty()) {
    throw ParamError("source", "a main sensor with source = live and [lidar3d]: a [lidar_source] section "
                     "(the MRPT Velodyne grabber section)", "'live'", "robot");
  }
  if (!lidar_stage && !lidar_source.section.empty()) {
    throw ParamError("section", "a [lidar3d] stage for the lidar's sweeps (the config has none)",
                     "'" + lidar_source.section + "'", "lidar_source");
  }
  if (!lidar_stage && !localize.vision && laser_source.section.empty()) {
    throw ParamError("source", "a main sensor with source = live: a [laser_source] section (the "
                     "MRPT laser) or, with the camera's [mirror], the [camera]", "'live'", "robot");
  }
  if (localize.tilting && !localize.vision && !dynamixel.enabled) {
    throw ParamError("enabled", "true with source = live and [tilting_laser]: the tilt of each "
                     "scan is the servo's position", "", "dynamixel");
  }
}

RobotConfig loadRobotConfig(const std::string& path) {
  RobotConfig c;
  c.file = path;
  io::ConfigReader reader(io::IniDocument::load(path));
  config::readConfig(reader, c.localize);
  // A pm-localize config's sections may head a robot config; its [compass] (the reference
  // compass, a test aid of pm-localize) is allowed and not used.
  reader.allowSection(config::kReferenceCompassSection);
  readRobot(reader, c);
  readInputsAndOutputs(reader, c);
  readDevices(reader, c);
  readHealthAndExploration(reader, c);
  reader.rejectUnknown();
  if (c.loop.map.empty()) fail(reader, "robot", "map", "is required (a .pmmap built by pm-map-build)");
  if (c.loop.source == "replay" && c.replay.log.empty()) {
    fail(reader, "replay", "log", "is required with [robot] source = replay");
  }
  reader.validate("robot", [&] { c.validate(); });
  return c;
}

}  // namespace pm::robot
