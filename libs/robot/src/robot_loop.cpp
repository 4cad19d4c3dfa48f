#include "pm/robot/robot_loop.hpp"

#include <fstream>
#include <ostream>

#include "command_input.hpp"
#include "loop_sources.hpp"
#include "pm/command/datagram.hpp"
#include "pm/devices/camera.hpp"
#include "pm/devices/udp.hpp"
#include "pm/devices/usb.hpp"
#include "pm/io/error.hpp"
#include "pm/io/text.hpp"
#include "pm/robot/cycle_stats.hpp"
#include "pm/robot/last_pose.hpp"
#include "pm/robot/replay_source.hpp"
#include "pm/robot/session_rawlog.hpp"
#include "pm/sensor_stage/sensor_stage.hpp"
#include "signals.hpp"

namespace pm::robot {
namespace {

double wallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct RobotLoop::Impl {
  Impl(const RobotConfig& c, const OpenOptions& o, std::ostream& e)
      : cfg(c), opt(o), err(e), drops(e), replay(!o.external_feed && c.loop.source == "replay") {}

  // --- open, stage by stage (a stop request is honoured between them) ---
  void checkStop() const;
  void openMap();
  void chooseStart();
  void openReplay();
  void openInputs();
  void openCommands();
  void openOutputs();
  void openCore();

  void pollUsb();
  PoseMessage step(double t, const PointCloud& points) { return core->addPoints(t, points); }
  void input(const InputMessage& m);
  void savePose();
  void closeFiles();

  const RobotConfig cfg;
  const OpenOptions opt;
  std::ostream& err;
  DropLog drops;
  const bool replay;  // the replayed log is the source (not live, not an external feed)
  std::shared_ptr<const mapfile::MapData> map;
  std::string map_name;
  std::unique_ptr<sensor_stage::SensorStage> stage;
  StartPose start;
  bool use_compass = false;
  std::unique_ptr<RobotCore> core;
  // Sources.
  std::unique_ptr<ReplaySource> replay_source;
  std::string replay_error;  // why the replayed log broke off, "" when whole
  std::unique_ptr<devices::UdpReceiver> odom_udp;
  InputFilter udp_filter;
  std::unique_ptr<SerialOdometry> serial;
  std::unique_ptr<LiveLaser> laser;
  std::unique_ptr<LiveLidar> lidar;
  std::size_t lidar_sweeps = 0;
  // The odometry of the last second, handed to each live sweep for its deskew (as the log
  // readers hand it to theirs).
  replay::SweepOdometry sweep_odometry;
  std::unique_ptr<ServoTilt> servo;
  std::size_t untilted_scans = 0;  // live tilting laser: scans with no servo reading near them
  std::unique_ptr<devices::Camera> camera;
  std::size_t camera_frames = 0;
  std::unique_ptr<devices::UsbWatcher> usb;
  std::unique_ptr<CommandInput> commands;
  // Outputs.
  std::unique_ptr<devices::UdpSender> pose_out;
  std::unique_ptr<SessionRawlog> rawlog;
  std::ofstream jsonl;
  // Bookkeeping.
  CycleStats stats;
  std::uint64_t sequence = 0;
  RobotState last_state = RobotState::kInitialising;
  bool laser_stop_reported = false;
  Clock::time_point last_save = Clock::now();
  bool closed = false;
};

void RobotLoop::Impl::checkStop() const {
  if (stopSignalled() || (opt.stop && *opt.stop)) throw OpenInterrupted();
}

void RobotLoop::Impl::openMap() {
  if (opt.map) {
    map = opt.map;
    map_name = opt.map_name.empty() ? std::string("the map given") : opt.map_name;
  } else {
    io::requireFile(cfg.loop.map);
    err << "pm-robot: loading the map " << cfg.loop.map << "\n";  // large maps take a while
    map = std::make_shared<const mapfile::MapData>(mapfile::readPmMap(cfg.loop.map));
    map_name = cfg.loop.map;
  }
  const sensor_stage::StageNames names{cfg.file, map_name, ""};
  sensor_stage::checkMap(cfg.localize, *map, names);
  stage = sensor_stage::makeSensorStage(cfg.localize, names);
}

void RobotLoop::Impl::chooseStart() {
  if (opt.init) {
    start = {StartPose::Kind::kPose, *opt.init,
             opt.init_restored ? "the pose restored" : "the command line", opt.init_covariance,
             opt.init_restored};
  } else if (!opt.global && !cfg.last_pose.file.empty()) {
    if (const auto saved = loadLastPose(cfg.last_pose.file)) {
      start = {StartPose::Kind::kPose, saved->pose, "the last pose saved in " + cfg.last_pose.file,
               std::nullopt, true};
    }
  }
  if (start.kind == StartPose::Kind::kGlobal) start.origin = "global localisation";
}

void RobotLoop::Impl::openReplay() {
  sensor_stage::requireLog(cfg.replay.log);
  ReplayLog log = replay::loadReplayLog(cfg.replay.log, cfg.localize.replay,
                                        {true, cfg.localize.replay.compass_label});
  replay_error = log.error;
  if (!log.error.empty()) err << "pm-robot: warning: " << log.error << " (replaying what came before)\n";
  use_compass = log.has_compass;
  sensor_stage::countSteps(*stage, log);  // a camera config needs the log's images
  err << "pm-robot: replaying " << cfg.replay.log << " (" << log.format << ", "
      << log.events.size() << " events) at " << cfg.replay.speed << "x\n";
  replay_source = std::make_unique<ReplaySource>(
      std::make_unique<FaultInjectingSource>(std::make_unique<OwnedLogSource>(std::move(log)), cfg.replay),
      cfg.replay.speed);
}

void RobotLoop::Impl::openInputs() {
  if (cfg.odometry_in.enabled) {
    odom_udp = std::make_unique<devices::UdpReceiver>(cfg.odometry_in.address,
                                                      static_cast<std::uint16_t>(cfg.odometry_in.port));
    err << "pm-robot: odometry/compass input on UDP " << cfg.odometry_in.address << ":" << odom_udp->port() << "\n";
    use_compass = true;  // compass lines may come; the Localizer uses a heading only once it has one
  }
  if (cfg.odometry_serial.enabled) {
    serial = std::make_unique<SerialOdometry>(cfg.odometry_serial);  // opened in the loop
    use_compass = true;
  }
  if (replay) return;
  if (!cfg.laser_source.section.empty()) laser = std::make_unique<LiveLaser>(cfg.file, cfg.laser_source);
  if (!cfg.lidar_source.section.empty()) lidar = std::make_unique<LiveLidar>(cfg.file, cfg.lidar_source);
  if (cfg.dynamixel.enabled) servo = std::make_unique<ServoTilt>(cfg.dynamixel);
  const bool camera_stage = stage->stepInput() == sensor_stage::StepInput::kImage;
  if (cfg.camera.enabled || camera_stage) camera = std::make_unique<devices::Camera>(cfg.camera.device);
  if (cfg.usb.watch) {
    err << "pm-robot: " << devices::formatDeviceList(devices::listUsbDevices());
    usb = std::make_unique<devices::UsbWatcher>();
    if (!usb->active()) err << "pm-robot: USB hot-plug: " << usb->error() << "\n";
  }
}

// Also with an external feed: the command datagram is pm-robot's own input, whatever feeds
// the sensors.
void RobotLoop::Impl::openCommands() {
  if (!cfg.command_in.enabled) return;
  commands = std::make_unique<CommandInput>(cfg.command_in);
  err << "pm-robot: command input on UDP " << cfg.command_in.address << ":" << commands->port()
      << (commands->keyed() ? " (HMAC-SHA256 key " + cfg.command_in.key_file + ")"
                            : " (no key: loopback only)")
      << "\n";
}

void RobotLoop::Impl::openOutputs() {
  if (!opt.external_feed) {
    pose_out = std::make_unique<devices::UdpSender>(cfg.udp_out.address,
                                                    static_cast<std::uint16_t>(cfg.udp_out.port));
  }
  if (!cfg.output.session_rawlog.empty()) rawlog = std::make_unique<SessionRawlog>(cfg.output.session_rawlog);
  if (!cfg.output.jsonl.empty()) {
    jsonl.open(cfg.output.jsonl, std::ios::trunc);
    if (!jsonl) throw io::InputError(cfg.output.jsonl, "", "cannot create the JSON-lines log");
  }
}

void RobotLoop::Impl::openCore() {
  if (opt.external_feed) use_compass = opt.compass_expected;
  const CoreParams params{cfg.localize.localizer, cfg.health, cfg.exploration};
  core = std::make_unique<RobotCore>(map->matchField(), map->occupancy, params, start, use_compass);
  err << "pm-robot: starting from " << start.origin << "; " << stage->name() << " stage";
  if (!opt.external_feed) {
    err << "; " << cfg.loop.period_ms << " ms cycle; poses to UDP " << cfg.udp_out.address << ":"
        << cfg.udp_out.port << " (" << cfg.udp_out.format << ")";
  }
  err << "\n";
}

RobotLoop::RobotLoop(const RobotConfig& config, const OpenOptions& options, std::ostream& log)
    : impl_(std::make_unique<Impl>(config, options, log)) {
  Impl& m = *impl_;
  config.validate();
  m.checkStop();
  m.openMap();
  m.checkStop();
  m.chooseStart();
  if (m.replay) m.openReplay();
  m.checkStop();
  if (!options.external_feed) m.openInputs();
  m.openCommands();
  m.checkStop();
  m.openOutputs();
  m.openCore();
}

RobotLoop::~RobotLoop() {
  // Unwinding or a caller that forgot close(): the files are closed and the pose saved,
  // without the statistics.
  if (impl_ && !impl_->closed) {
    impl_->closed = true;
    impl_->closeFiles();
    impl_->savePose();
  }
}

// --- the steps ---

void RobotLoop::Impl::input(const InputMessage& m) {
  if (m.kind == InputMessage::Kind::kOdometry) {
    ReplayEvent e = ReplayEvent::odometryAt(m.t_s, m.t_s, m.odometry, "");
    sweep_odometry.pass(e);
    core->addOdometry(m.t_s, m.odometry);
    if (rawlog) rawlog->addOdometry(m.t_s, m.odometry);
  } else {
    core->addCompass(m.t_s, m.heading_rad);
    if (rawlog) rawlog->addCompass(m.t_s, m.heading_rad);
  }
}

double RobotLoop::sourceTime(Clock::time_point now) const {
  return impl_->replay_source ? impl_->replay_source->logTime(now) : wallSeconds();
}

void RobotLoop::odometry(double t, const Pose2D& odometry) {
  InputMessage m;
  m.t_s = t;
  m.odometry = odometry;
  impl_->input(m);
}

void RobotLoop::compass(double t, double heading_rad) {
  InputMessage m;
  m.kind = InputMessage::Kind::kCompass;
  m.t_s = t;
  m.heading_rad = heading_rad;
  impl_->input(m);
}

std::optional<PoseMessage> RobotLoop::scan(const sensors::LaserScan& scan,
                                           std::optional<double> measured_tilt_rad) {
  Impl& m = *impl_;
  if (m.rawlog) m.rawlog->addScan(scan);
  // With the camera its frames are the steps (as in pm-localize).
  if (m.stage->stepInput() != sensor_stage::StepInput::kLaserScan) return std::nullopt;
  return m.step(scan.t, m.stage->fromScan(scan, measured_tilt_rad));
}

std::optional<PoseMessage> RobotLoop::sweep(sensors::PointSweep sweep) {
  Impl& m = *impl_;
  if (m.rawlog) m.rawlog->addSweep(sweep);
  if (m.stage->stepInput() != sensor_stage::StepInput::kPoints) return std::nullopt;
  const double t = sweep.t;
  ReplayEvent e = ReplayEvent::pointsAt(t, t, std::move(sweep), "");
  if (e.sweep.odometry.empty()) m.sweep_odometry.pass(e);
  return m.step(t, m.stage->fromPoints(e.sweep));
}

std::optional<PoseMessage> RobotLoop::image(double t, const cv::Mat& bgr) {
  Impl& m = *impl_;
  if (m.stage->stepInput() != sensor_stage::StepInput::kImage) return std::nullopt;
  return m.step(t, m.stage->fromImage(bgr));
}

PoseMessage RobotLoop::status(double now_s) const { return impl_->core->status(now_s); }

void RobotLoop::publish(PoseMessage msg) {
  Impl& m = *impl_;
  msg.sequence = m.sequence++;
  if (m.pose_out) m.pose_out->send(m.cfg.udp_out.format == "json" ? encodeJson(msg) : encodeBinary(msg));
  if (m.jsonl.is_open()) m.jsonl << encodeJson(msg) << "\n";
  if (msg.state != m.last_state) {
    m.err << "pm-robot: " << toString(m.last_state) << " -> " << toString(msg.state) << ": "
          << msg.reason << "\n";
    m.last_state = msg.state;
  }
}

// --- runtime commands ---

void RobotLoop::setPose(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance) {
  impl_->core->setPose(pose, covariance);
  impl_->err << "pm-robot: pose set by command to " << io::formatNumber("%.3f", pose.x) << ", "
             << io::formatNumber("%.3f", pose.y) << ", " << io::formatNumber("%.4f", pose.theta)
             << "\n";
}

void RobotLoop::relocalise(std::optional<Pose2D> seed) {
  impl_->core->relocalise(seed);
  impl_->err << "pm-robot: global localisation by command" << (seed ? ", seeded" : "") << "\n";
}

void RobotLoop::switchMap(const std::string& pmmap, std::optional<Pose2D> pose) {
  io::requireFile(pmmap);
  switchMap(std::make_shared<const mapfile::MapData>(mapfile::readPmMap(pmmap)), pmmap, pose);
}

void RobotLoop::switchMap(std::shared_ptr<const mapfile::MapData> map, const std::string& name,
                          std::optional<Pose2D> pose) {
  Impl& m = *impl_;
  sensor_stage::checkMap(m.cfg.localize, *map, {m.cfg.file, name, ""});
  m.core->switchMap(map->matchField(), map->occupancy, pose);
  m.map = std::move(map);  // the old map is freed only now that the core no longer uses it
  m.map_name = name;
  m.err << "pm-robot: map " << name << (pose ? ", tracking from the pose given" : ", global localisation")
        << "\n";
}

namespace {
std::optional<Pose2D> poseOf(const std::optional<command::PoseWithCovariance>& p) {
  return p ? std::optional<Pose2D>(p->pose) : std::nullopt;
}
}  // namespace

CommandOutcome RobotLoop::apply(const command::Command& c, std::uint64_t counter) {
  Impl& m = *impl_;
  try {
    if (const auto* sp = std::get_if<command::SetPose>(&c)) {
      setPose(sp->pose.pose, sp->pose.covariance);
    } else if (const auto* r = std::get_if<command::Relocalise>(&c)) {
      relocalise(poseOf(r->seed));
    } else {
      const auto& sm = std::get<command::SwitchMap>(c);
      std::string path = sm.map;
      if (sm.by == command::SwitchMap::By::kName) {
        const auto it = m.cfg.site_maps.find(sm.map);
        if (it == m.cfg.site_maps.end()) return {false, "no map '" + sm.map + "' in [maps] of " + m.cfg.file};
        path = it->second;
      }
      switchMap(path, poseOf(sm.pose));
      if (sm.pose) m.core->setPose(sm.pose->pose, sm.pose->covariance);  // with its covariance
    }
  } catch (const std::exception& e) {  // a map that cannot be used, a pose the core refuses
    return {false, e.what()};
  }
  const double t = m.core->lastOdometryTime().value_or(sourceTime(Clock::now()));
  const std::string body = command::encodeDatagram({counter, c});
  if (m.rawlog) m.rawlog->addCommand(t, body);
  if (m.jsonl.is_open()) m.jsonl << encodeCommandJson(t, body) << "\n";
  return {true, ""};
}

std::uint16_t RobotLoop::commandPort() const { return impl_->commands ? impl_->commands->port() : 0; }

const command::CommandCounters* RobotLoop::commandCounters() const {
  return impl_->commands ? &impl_->commands->counters() : nullptr;
}

const RobotCore& RobotLoop::core() const { return *impl_->core; }
const mapfile::MapData& RobotLoop::map() const { return *impl_->map; }
const std::string& RobotLoop::mapName() const { return impl_->map_name; }
std::uint64_t RobotLoop::published() const { return impl_->sequence; }

// --- the cycle ---

void RobotLoop::Impl::pollUsb() {
  if (!usb) return;
  for (const auto& ev : usb->poll()) {
    err << "pm-robot: USB " << (ev.arrived ? "plugged in: " : "unplugged: ") << devices::describe(ev.device) << "\n";
    if (ev.arrived && ev.device.kind == devices::UsbKind::kHokuyoUrg && laser) laser->reopenSoon();
  }
}

bool RobotLoop::poll(Clock::time_point now) {
  Impl& m = *impl_;
  const double now_s = sourceTime(now);
  const MessageSink sink = [&m](const InputMessage& in) { m.input(in); };
  m.pollUsb();
  if (m.odom_udp) drainUdp(*m.odom_udp, m.udp_filter, kMaxDatagramsPerCycle, sink, m.drops);
  if (m.serial) m.serial->poll(now, sink, m.drops, m.err);
  if (m.commands) {
    m.commands->poll(kMaxDatagramsPerCycle, [this, &m](const command::Datagram& d) {
      const CommandOutcome o = apply(d.command, d.counter);
      if (!o.accepted) m.err << "pm-robot: " << command::verbOf(d.command) << " refused: " << o.why << "\n";
    }, m.err);
  }
  bool stepped = pollReplay(now);
  if (m.servo) m.servo->poll(now_s, m.err);
  stepped = pollLaser(now) || stepped;
  stepped = pollLidar(now) || stepped;
  stepped = pollCamera(now_s) || stepped;
  return stepped;
}

bool RobotLoop::stopRequested() const {
  return stopSignalled() || (impl_->opt.stop && *impl_->opt.stop);
}

// The replayed log's events due by `now`, in file order; a stop request ends the cycle
// between two steps.
bool RobotLoop::pollReplay(Clock::time_point now) {
  Impl& m = *impl_;
  if (!m.replay_source) return false;
  bool stepped = false;
  for (const ReplayEvent& e : m.replay_source->due(now)) {
    if (stopRequested()) break;
    switch (e.type) {
      case ReplayEvent::Type::kOdometry: odometry(e.t, e.odometry); break;
      case ReplayEvent::Type::kCompass: compass(e.t, e.compass_heading_rad); break;
      case ReplayEvent::Type::kCommand: replayCommand(e); break;
      case ReplayEvent::Type::kScan:
        if (m.rawlog) m.rawlog->addScan(e.scan);
        [[fallthrough]];
      case ReplayEvent::Type::kImage:
      case ReplayEvent::Type::kPoints:
        if (!m.stage->isStep(e)) break;
        publish(m.step(e.t, sensor_stage::stepPoints(*m.stage, e, m.cfg.replay.log)));
        stepped = true;
        break;
    }
  }
  return stepped;
}

// A command recorded in a replayed session rawlog: applied again where it was.
void RobotLoop::replayCommand(const ReplayEvent& e) {
  const command::ParseResult r = command::parseBody(e.command);
  const CommandOutcome o = r.outcome == command::ParseOutcome::kOk
                               ? apply(r.datagram.command, r.datagram.counter)
                               : CommandOutcome{false, r.why};
  if (!o.accepted) impl_->err << "pm-robot: replayed command at " << e.where << " refused: " << o.why << "\n";
}

bool RobotLoop::pollLaser(Clock::time_point now) {
  Impl& m = *impl_;
  if (!m.laser) return false;
  bool stepped = false;
  const bool tilting = m.cfg.localize.tilting && m.stage->stepInput() == sensor_stage::StepInput::kLaserScan;
  for (const sensors::LaserScan& s : m.laser->poll(now, m.err)) {
    std::optional<double> tilt;
    if (tilting) {
      tilt = m.servo ? m.servo->tiltAt(s.t) : std::nullopt;
      if (!tilt) {
        if (m.rawlog) m.rawlog->addScan(s);
        ++m.untilted_scans;  // a scan with no servo reading near it is not used
        continue;
      }
    }
    if (const std::optional<PoseMessage> msg = scan(s, tilt)) {
      publish(*msg);
      stepped = true;
    }
  }
  return stepped;
}

bool RobotLoop::pollLidar(Clock::time_point now) {
  Impl& m = *impl_;
  if (!m.lidar) return false;
  bool stepped = false;
  for (sensors::PointSweep& s : m.lidar->poll(now, m.err)) {
    if (stopRequested()) break;
    ++m.lidar_sweeps;
    if (const std::optional<PoseMessage> msg = sweep(std::move(s))) {
      publish(*msg);
      stepped = true;
    }
  }
  return stepped;
}

bool RobotLoop::pollCamera(double now_s) {
  Impl& m = *impl_;
  if (!m.camera) return false;
  std::optional<devices::CameraFrame> f = m.camera->take();
  if (!f) return false;
  ++m.camera_frames;
  try {
    // Stamped on the source clock when taken (the grabber's stamp is steady-clock).
    if (const std::optional<PoseMessage> msg = image(now_s, f->image)) {
      publish(*msg);
      return true;
    }
  } catch (const sensor_stage::StageError& bad) {
    m.err << "pm-robot: camera frame " << f->index << " dropped: " << bad.what() << "\n";
  }
  return false;
}

void RobotLoop::Impl::savePose() {
  if (cfg.last_pose.file.empty() || !core || !core->lastEstimate()) return;
  const track::EkfState& e = *core->lastEstimate();
  try {
    saveLastPose(cfg.last_pose.file, {core->lastEstimateTime(), e.pose, e.covariance(0, 0),
                                      e.covariance(1, 1), e.covariance(2, 2)});
  } catch (const io::InputError& ex) {
    err << "pm-robot: cannot save the last pose: " << ex.what() << "\n";
  }
}

void RobotLoop::endCycle(Clock::time_point now, bool stepped) {
  Impl& m = *impl_;
  if (!stepped) {
    const PoseMessage msg = m.core->status(sourceTime(now));
    if (msg.state == RobotState::kLost && msg.reason.rfind("laser silent", 0) == 0 &&
        !m.laser_stop_reported) {
      m.err << "pm-robot: the laser has stopped: " << msg.reason << "; still running and publishing\n";
      m.laser_stop_reported = true;
    }
    if (msg.state != RobotState::kLost) m.laser_stop_reported = false;
    publish(msg);
  }
  if (m.rawlog) m.rawlog->flush();
  if (m.jsonl.is_open()) m.jsonl.flush();
  if (std::chrono::duration<double>(now - m.last_save).count() >= m.cfg.last_pose.interval_s) {
    m.last_save = now;
    m.savePose();
  }
}

void RobotLoop::recordCycle(const PeriodicTimer::CycleEnd& end) {
  impl_->stats.add(end.work_us, end.missed);
}

bool RobotLoop::replayFinished() const {
  return impl_->replay_source && impl_->replay_source->finished();
}

const std::string& RobotLoop::replayError() const { return impl_->replay_error; }

void RobotLoop::report() const {
  const Impl& m = *impl_;
  m.err << "pm-robot: " << m.stats.summary() << "\n";
  m.err << "pm-robot: localizer steps " << m.core->steps() << ", datagrams sent " << m.sequence;
  if (m.pose_out && m.pose_out->failures()) m.err << " (" << m.pose_out->failures() << " refused)";
  m.err << "\n";
  if (m.odom_udp) m.err << "pm-robot: UDP odometry/compass input: " << countersText(m.udp_filter.counters()) << "\n";
  if (m.serial) m.err << "pm-robot: serial odometry/compass input: " << countersText(m.serial->counters()) << "\n";
  if (m.camera) m.err << "pm-robot: camera frames " << m.camera_frames << "\n";
  if (m.lidar) {
    m.err << "pm-robot: lidar sweeps " << m.lidar_sweeps << " (dropped by the driver's queue "
          << m.lidar->dropped() << ")\n";
  }
  if (m.commands) m.err << "pm-robot: command input: " << commandCountersText(m.commands->counters()) << "\n";
  if (m.servo && m.cfg.localize.tilting) {
    m.err << "pm-robot: tilting-laser scans without a servo reading " << m.untilted_scans << "\n";
  }
}

void RobotLoop::Impl::closeFiles() {
  if (rawlog) rawlog->close();
  if (jsonl.is_open()) jsonl.close();
}

void RobotLoop::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.closeFiles();
  m.savePose();
  report();
}

}  // namespace pm::robot
