#include "inputs.hpp"

#include <cstdio>

#include "pm/config/config_path.hpp"
#include "pm/evaluation/reference_compass.hpp"
#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"
#include "pm/io/tum.hpp"
#include "pm/rosbag/bag.hpp"
#include "pm/io/text.hpp"

namespace pm::localize_tool {
namespace {

std::string fmt(const char* f, double a) { return io::formatNumber(f, a); }

void checkStartScan(const Options& o, std::size_t total_scans) {
  if (o.start_scan > 0 && static_cast<std::size_t>(o.start_scan) >= total_scans) {
    throw UsageError("--start-scan " + std::to_string(o.start_scan) +
                     " is past the end of the log: " + o.log + " has " +
                     std::to_string(total_scans) + " scans (allowed 0.." +
                     std::to_string(total_scans == 0 ? 0 : total_scans - 1) + ")");
  }
}

// The bag-only options on a log that is no bag would be ignored: refused instead.
void checkBagOptions(const Options& o) {
  const std::pair<const char*, const std::string*> bag_options[] = {
      {"--scan-topic", &o.scan_topic},
      {"--odom-topic", &o.odom_topic},
      {"--odom-frame", &o.odom_frame},
      {"--base-frame", &o.base_frame}};
  for (const auto& [name, value] : bag_options) {
    if (!value->empty() && !rosbag::looksLikeBag(o.log)) {
      throw io::InputError(o.log, "", std::string(name) + " selects what to read from a ROS bag, "
                                          "but this log is no bag (CARMEN or MRPT rawlog)");
    }
  }
}

// The config file (or the built-in defaults) with the command line's overrides.
void readConfig(const Options& o, Inputs& in) {
  config::LocalizeConfig& cfg = in.cfg;
  if (!o.config.empty()) {
    in.config_file = config::resolveConfigPath(o.config);
    // An empty file is a mistake, not a wish for the defaults (which no --config gives).
    if (io::IniDocument::load(in.config_file).sectionNames().empty()) {
      throw io::InputError(in.config_file, "", "holds no section; leave --config out for the "
                                               "built-in defaults");
    }
    io::ConfigReader reader(io::IniDocument::load(in.config_file));
    config::readConfig(reader, cfg);
    evaluation::readReferenceCompass(reader, in.reference_compass);
    reader.rejectUnknown();
  }
  checkBagOptions(o);
  if (!o.sensor.empty()) cfg.replay.sensor_label = o.sensor;
  if (!o.scan_topic.empty()) cfg.replay.scan_topic = o.scan_topic;
  if (!o.odom_topic.empty()) cfg.replay.odom_topic = o.odom_topic;
  if (!o.odom_frame.empty()) cfg.replay.odom_frame = o.odom_frame;
  if (!o.base_frame.empty()) cfg.replay.base_frame = o.base_frame;
  in.compass = parseCompassSpec(o.compass.empty() ? "log" : o.compass);
}

replay::ReplayCompassOptions logCompass(const Inputs& in) {
  return {in.compass.kind == CompassSpec::Kind::kLog, in.cfg.replay.compass_label};
}

// Streamed: the reader thread starts before the map is read, so opening and
// decompressing the log overlap the map load. A reference compass needs the whole log
// (its readings are made from it), a camera config is checked against the whole log.
void startStream(const Options& o, Inputs& in) {
  in.streamed = !o.whole_log && replay::streamable(o.log) && !in.cfg.vision &&
                in.compass.kind != CompassSpec::Kind::kReference;
  if (!in.streamed) return;
  in.source = std::make_unique<replay::ThreadedLogSource>(
      [path = o.log, params = in.cfg.replay,
       compass = logCompass(in)]() -> std::unique_ptr<replay::LogSource> {
        return replay::openLog(path, params, compass);
      });
}

// --init FILE.tum: the file's first pose.
std::optional<Pose2D> startPose(const Options& o) {
  if (o.init_file.empty()) return o.init;
  const std::vector<io::TumPose> poses = io::readTum(o.init_file);
  if (poses.empty()) throw io::InputError(o.init_file, "", "--init: the TUM file holds no pose");
  return poses.front().pose;
}

void checkInitInside(const Options& o, const Inputs& in) {
  if (!in.init) return;
  const auto& g = in.map.occupancy.geometry;  // 2D and 3D maps alike
  const Pose2D& p = *in.init;
  const double x1 = g.origin_x + g.width * g.resolution;
  const double y1 = g.origin_y + g.height * g.resolution;
  if (p.x >= g.origin_x && p.y >= g.origin_y && p.x <= x1 && p.y <= y1) return;
  throw io::InputError(o.map, "", "initial pose (" + fmt("%g", p.x) + ", " + fmt("%g", p.y) +
                                      ") is outside the map, which covers x in [" +
                                      fmt("%g", g.origin_x) + ", " + fmt("%g", x1) + "], y in [" +
                                      fmt("%g", g.origin_y) + ", " + fmt("%g", y1) + "]");
}

void loadMap(const Options& o, Inputs& in) {
  const Clock::time_point map_t0 = Clock::now();
  in.map = mapfile::readPmMap(o.map);
  in.times.map_load_s = secondsSince(map_t0);
  sensor_stage::checkMap(in.cfg, in.map, {o.config, o.map, o.lut});
  checkInitInside(o, in);
}

// Compass: from the log (rawlog IMU yaw), made from a reference (a test aid), or none.
// Without --compass a log's own compass is used when it has one.
void loadLog(const Options& o, Inputs& in) {
  const Clock::time_point log_t0 = Clock::now();
  if (!in.streamed) {
    in.log = replay::loadReplayLog(o.log, in.cfg.replay, logCompass(in));
  } else {  // open: its format and compass are known (the events come in the loop)
    in.log = static_cast<replay::ThreadedLogSource&>(*in.source).info();
  }
  in.times.log_wait_s = secondsSince(log_t0);
  if (in.compass.kind == CompassSpec::Kind::kReference) {
    evaluation::insertCompassEvents(
        in.log, evaluation::referenceCompass(
                    in.log, evaluation::loadReference(in.compass.reference), in.reference_compass));
  }
  if (!o.compass.empty() && in.compass.kind == CompassSpec::Kind::kLog && !in.log.has_compass) {
    throw io::InputError(o.log, "", "--compass log: the log holds no compass reading");
  }
  in.use_compass = in.log.has_compass && in.compass.kind != CompassSpec::Kind::kNone;
}

// Every input file is checked before any is read (the log may be a ROS 2 bag folder, its
// reader checks it), so a directory or a missing file is named as such whatever its
// reader would make of it.
void requireInputFiles(const Options& o) {
  for (const std::string* f : {&o.map, &o.reference, &o.relations, &o.init_file, &o.lut}) {
    if (!f->empty()) io::requireFile(*f);
  }
  for (const auto& [name, file] : o.site_maps) io::requireFile(file);
  const CompassSpec compass = parseCompassSpec(o.compass.empty() ? "log" : o.compass);
  if (compass.kind == CompassSpec::Kind::kReference) io::requireFile(compass.reference);
  sensor_stage::requireLog(o.log);
}

}  // namespace

Inputs loadInputs(const Options& o) {
  Inputs in;
  readConfig(o, in);
  requireInputFiles(o);
  in.init = startPose(o);
  startStream(o, in);
  loadMap(o, in);
  loadLog(o, in);
  in.stage = sensor_stage::makeSensorStage(in.cfg, {o.config, o.map, o.lut});
  in.camera = in.stage->stepInput() == sensor_stage::StepInput::kImage;
  if (!o.reference.empty()) in.reference = evaluation::loadReference(o.reference);
  if (!o.relations.empty()) {
    in.relations = evaluation::readRelations(o.relations);
    if (in.relations->empty()) throw io::InputError(o.relations, "", "holds no relation");
  }
  if (in.streamed) return in;  // the scans are counted as they come (finishStream)
  in.total_scans = sensor_stage::countSteps(*in.stage, in.log);
  checkStartScan(o, in.total_scans);
  return in;
}

void finishStream(const Options& o, Inputs& in, std::size_t scans) {
  if (!in.streamed) return;
  const auto* threaded = static_cast<const replay::ThreadedLogSource*>(in.source.get());
  in.log = static_cast<const replay::LogReader*>(threaded->inner())->info();
  in.total_scans = scans;
  if (scans == 0 && in.log.error.empty()) {
    throw io::InputError(o.log, "", sensor_stage::noStepsMessage(*in.stage));
  }
  checkStartScan(o, in.total_scans);
}

}  // namespace pm::localize_tool
