#include "pm/robot/loop_port.hpp"

#include <ostream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "pm/config/config.hpp"
#include "pm/io/error.hpp"

namespace pm::robot {

RobotConfig shellRobotConfig(const std::string& localize_ini, const std::string& map) {
  RobotConfig c;
  c.file = localize_ini;
  c.localize = config::loadLocalizeConfig(localize_ini);
  c.loop.map = map;
  // [robot] source stays at its default: with an external feed no source is opened (a
  // "live" one would ask for its laser section).
  c.usb.watch = false;
  return c;
}

LoopPort::LoopPort(RobotConfig config, LoopPortOptions options, std::ostream& log)
    : cfg_(std::move(config)), opt_(std::move(options)), log_(log) {
  if (!cfg_.loop.map.empty()) open(nullptr, cfg_.loop.map, opt_.initial_pose, true);
}

LoopPort::~LoopPort() { close(); }

void LoopPort::close() {
  if (loop_) loop_->close();
}

void LoopPort::open(std::shared_ptr<const mapfile::MapData> map, const std::string& name,
                    const std::optional<command::PoseWithCovariance>& pose, bool restored) {
  OpenOptions o;
  o.external_feed = true;
  o.compass_expected = opt_.compass_expected;
  o.map = std::move(map);
  o.map_name = o.map ? name : "";
  if (pose) {
    o.init = pose->pose;
    o.init_covariance = pose->covariance;
    o.init_restored = restored;
  }
  loop_ = std::make_unique<RobotLoop>(cfg_, o, log_);
}

PoseMessage LoopPort::addScan(const ShellScan& s) {
  if (!loop_) throw std::logic_error("LoopPort::addScan before a map");
  // The odometry at the scan's stamp first, as a bag's tf before its scan in pm-localize.
  loop_->odometry(s.scan.t, s.odometry);
  std::optional<PoseMessage> m = loop_->scan(s.scan);
  PoseMessage out = m ? *m : loop_->status(s.scan.t);
  out.sequence = loop_->published();
  loop_->publish(out);
  return out;
}

PoseMessage LoopPort::addSweep(const ShellSweep& s) {
  if (!loop_) throw std::logic_error("LoopPort::addSweep before a map");
  // The readings across the sweep that the loop has not had yet, then the stamp's, as a
  // bag's odometry before its cloud in pm-localize (the tracker predicts through them).
  for (const sensors::OdometrySample& o : s.sweep.odometry) {
    if (o.t <= last_odometry_t_ || o.t >= s.sweep.t) continue;
    loop_->odometry(o.t, o.pose);
    last_odometry_t_ = o.t;
  }
  if (s.sweep.t > last_odometry_t_) {
    loop_->odometry(s.sweep.t, s.odometry);
    last_odometry_t_ = s.sweep.t;
  }
  const double t = s.sweep.t;
  std::optional<PoseMessage> m = loop_->sweep(s.sweep);
  PoseMessage out = m ? *m : loop_->status(t);
  out.sequence = loop_->published();
  loop_->publish(out);
  return out;
}

StepSensor LoopPort::steps() const {
  return cfg_.localize.lidar ? StepSensor::kSweeps : StepSensor::kScans;
}

void LoopPort::addCompass(double t, double heading_rad) {
  if (loop_) loop_->compass(t, heading_rad);
}

namespace {
std::optional<Pose2D> poseOf(const std::optional<command::PoseWithCovariance>& p) {
  return p ? std::optional<Pose2D>(p->pose) : std::nullopt;
}
}  // namespace

CommandOutcome LoopPort::apply(const command::Command& c) {
  if (!loop_) return {false, "no map yet"};
  return loop_->apply(c);  // recorded in the loop's outputs as pm-robot's commands are
}

CommandOutcome LoopPort::setMap(ShellMap map, std::optional<command::PoseWithCovariance> pose) {
  if (!opt_.grid_to_map) return {false, "this port cannot build a map from a grid"};
  const std::string name = map.description;
  try {
    std::shared_ptr<const mapfile::MapData> built = opt_.grid_to_map(std::move(map));
    if (!loop_) {
      if (pose) {
        open(std::move(built), name, pose, false);  // a pose given with the map is believed
      } else {
        open(std::move(built), name, opt_.initial_pose, true);
      }
    } else {
      loop_->switchMap(std::move(built), name, poseOf(pose));
      if (pose) loop_->setPose(pose->pose, pose->covariance);
    }
  } catch (const std::exception& e) {
    return {false, e.what()};
  }
  return {true, ""};
}

std::vector<Pose2D> LoopPort::hypotheses() const {
  std::vector<Pose2D> out;
  if (!loop_) return out;
  const localize::Localizer& l = loop_->core().localizer();
  if (l.state() == localize::LocalizerState::kTracking) return out;
  for (const auto& h : l.global().hypotheses()) out.push_back(h.pose);
  return out;
}

std::optional<SavedPose> LoopPort::lastPose() const {
  if (!loop_ || !loop_->core().lastEstimate()) return std::nullopt;
  const track::EkfState& e = *loop_->core().lastEstimate();
  return SavedPose{loop_->core().lastEstimateTime(), e.pose, e.covariance(0, 0), e.covariance(1, 1),
                   e.covariance(2, 2)};
}

}  // namespace pm::robot
