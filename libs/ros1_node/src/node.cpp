#include "pm/ros1_node/node.hpp"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <mrpt/ros1bridge/pose.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <exception>

#include "pm/common/params.hpp"

#include "pm/ros1_node/convert.hpp"

namespace pm::ros1_node {
namespace {

ParamValue fromXmlRpc(XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v);
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<int>(v);
    case XmlRpc::XmlRpcValue::TypeDouble:
      return static_cast<double>(v);
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeArray:
      return OtherValue{"a list"};
    case XmlRpc::XmlRpcValue::TypeStruct:
      return OtherValue{"a dictionary"};
    default:
      return OtherValue{"a value of another type"};
  }
}

std::uint8_t diagnosticLevel(robot::RobotState s) {
  using diagnostic_msgs::DiagnosticStatus;
  switch (s) {
    case robot::RobotState::kTracking:
      return DiagnosticStatus::OK;
    case robot::RobotState::kLost:
      return DiagnosticStatus::ERROR;
    default:
      return DiagnosticStatus::WARN;
  }
}

// roscpp's throttled log macros time on the ROS clock, which under `rosbag play --clock`
// starts near 0 and may stand still: the first line would be held back for a whole period.
// These lines are throttled on the wall clock, the first one always shown.
bool wallThrottle(double& last_s, double period_s) {
  const double now = ros::WallTime::now().toSec();
  if (last_s > 0 && now - last_s < period_s) return false;
  last_s = now;
  return true;
}

diagnostic_msgs::KeyValue keyValue(const std::string& k, const std::string& v) {
  diagnostic_msgs::KeyValue kv;
  kv.key = k;
  kv.value = v;
  return kv;
}

}  // namespace

ParamMap privateParams(const ros::NodeHandle& private_nh) {
  ParamMap out;
  XmlRpc::XmlRpcValue all;
  if (!ros::param::get(private_nh.getNamespace(), all) ||
      all.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    return out;  // nothing set in the private namespace
  }
  for (auto& [key, value] : all) out[key] = fromXmlRpc(value);
  return out;
}

Pose2D globalToOdom(const Pose2D& estimate, const Pose2D& odometry) {
  return compose(estimate, inverse(odometry));
}

Node::Node(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeParams params,
           robot::LocaliserPort& port)
    : nh_(nh),
      private_nh_(private_nh),
      params_(std::move(params)),
      port_(port),
      tf_buffer_(ros::Duration(30.0)),
      tf_listener_(tf_buffer_, nh_),
      scans_(tf_buffer_, ScanTfParams{params_.odom_frame_id, params_.base_frame_id,
                                      params_.transform_tolerance}),
      clouds_(tf_buffer_, ScanTfParams{params_.odom_frame_id, params_.base_frame_id,
                                       params_.transform_tolerance}),
      sweeps_(port.steps() == robot::StepSensor::kSweeps),
      smoother_(params_.smooth_corrections_s) {
  params_.validate();
  // A queue of 100 (AMCL's is 2): a consumer busy for a moment still gets every pose.
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 100, true);
  cloud_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  scan_sub_ = nh_.subscribe("scan", 100, &Node::onScan, this);
  // A Velodyne's 10 Hz clouds of ~1 MB: a short queue (a busy node drops the oldest).
  if (sweeps_) cloud_sub_ = nh_.subscribe("points", 10, &Node::onCloud, this);
  initial_pose_sub_ = nh_.subscribe("initialpose", 2, &Node::onInitialPose, this);
  if (params_.use_map_topic) map_sub_ = nh_.subscribe("map", 1, &Node::onMap, this);
  if (params_.use_imu) imu_sub_ = nh_.subscribe("imu", 100, &Node::onImu, this);
  global_srv_ = nh_.advertiseService("global_localization", &Node::onGlobalLocalization, this);
  set_map_srv_ = nh_.advertiseService("set_map", &Node::onSetMap, this);
  // Scans waiting for tf leave on the next scan or, at the latest, on this timer. On the
  // wall clock: under `rosbag play --clock` sim time stops with the bag, and a timer on it
  // would leave the last scan waiting for good (1 of 600 on a loaded machine).
  const double drain_s = std::clamp(params_.transform_tolerance / 4, 0.005, 0.05);
  drain_timer_ =
      nh_.createWallTimer(ros::WallDuration(drain_s), [this](const ros::WallTimerEvent&) {
        drainScans();
        drainClouds();
      });
  if (params_.save_pose_rate > 0) {
    save_timer_ = nh_.createTimer(ros::Duration(1.0 / params_.save_pose_rate),
                                  [this](const ros::TimerEvent&) { saveLastPose(); });
  }
}

void Node::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (sweeps_) {  // the config's steps are a 3D lidar's: a scan has no stage to go through
    if (wallThrottle(last_refuse_log_, 5.0)) {
      ROS_WARN("pm_localize_node: scan on %s refused: the config's [lidar3d] stage takes "
               "PointCloud2 sweeps on %s", scan_sub_.getTopic().c_str(),
               cloud_sub_.getTopic().c_str());
    }
    return;
  }
  std::string frame = msg->header.frame_id;
  if (!frame.empty() && frame[0] == '/') frame.erase(0, 1);
  scans_.push(msg, frame, msg->header.stamp,
              {ros::Time::now().toSec(), ros::WallTime::now().toSec()});
  drainScans();
}

void Node::drainScans() {
  scans_.drain(
      {ros::Time::now().toSec(), ros::WallTime::now().toSec()},
      [this](sensor_msgs::LaserScan::ConstPtr&& msg, const ScanTransforms& tf) { step(msg, tf); },
      [this](sensor_msgs::LaserScan::ConstPtr&& msg, const std::string& why) {
        if (wallThrottle(last_drop_log_, 1.0)) {
          ROS_WARN("pm_localize_node: scan at %.6f dropped: %s", msg->header.stamp.toSec(),
                   why.c_str());
        }
      });
}

void Node::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  std::string frame = msg->header.frame_id;
  if (!frame.empty() && frame[0] == '/') frame.erase(0, 1);
  clouds_.push(msg, frame, msg->header.stamp,
               {ros::Time::now().toSec(), ros::WallTime::now().toSec()});
  drainClouds();
}

void Node::drainClouds() {
  clouds_.drain(
      {ros::Time::now().toSec(), ros::WallTime::now().toSec()},
      [this](sensor_msgs::PointCloud2::ConstPtr&& msg, const ScanTransforms& tf) {
        stepSweep(msg, tf);
      },
      [this](sensor_msgs::PointCloud2::ConstPtr&& msg, const std::string& why) {
        if (wallThrottle(last_drop_log_, 1.0)) {
          ROS_WARN("pm_localize_node: cloud at %.6f dropped: %s", msg->header.stamp.toSec(),
                   why.c_str());
        }
      });
}

bool Node::readyToStep(const char* what) {
  if (port_.hasMap()) return true;
  if (wallThrottle(last_drop_log_, 5.0)) {
    ROS_WARN("pm_localize_node: no map yet (waiting for %s), %s dropped",
             params_.use_map_topic ? "the map topic" : "map_file", what);
  }
  return false;
}

// The deskew's odometry from tf every 10 ms across the sweep: fine enough that tf2's own
// interpolation between the robot's readings (50 Hz and slower) is what the deskew sees.
constexpr double kSweepOdometryStepS = 0.01;
// A cloud without per-point times: the stage derives them from the azimuth over [lidar3d]
// sweep_period_s, so the odometry covers the longest span odometryAcross gives (0.5 s),
// as a bag's reader hands such a sweep its last readings.
constexpr double kUntimedSweepSpanS = 0.5;

void Node::stepSweep(const sensor_msgs::PointCloud2::ConstPtr& msg, const ScanTransforms& tf) {
  if (!readyToStep("cloud")) return;
  robot::PoseMessage m;
  try {
    robot::ShellSweep s{toPointSweep(*msg, tf.mount, cloud_sub_.getTopic()), tf.odometry};
    const std::vector<float>& dt = s.sweep.dt_s;
    const double oldest = dt.empty() ? 0.0 : double{*std::min_element(dt.begin(), dt.end())};
    const double span = dt.empty() ? kUntimedSweepSpanS : -std::min(0.0, oldest);
    s.sweep.odometry =
        odometryAcross(tf_buffer_, ScanTfParams{params_.odom_frame_id, params_.base_frame_id, 0.0},
                       msg->header.stamp, span, kSweepOdometryStepS);
    m = port_.addSweep(s);
  } catch (const std::exception& e) {  // a layout it cannot decode, a sweep the stage refuses
    if (wallThrottle(last_drop_log_, 1.0)) {
      ROS_WARN("pm_localize_node: cloud at %.6f dropped: %s", msg->header.stamp.toSec(), e.what());
    }
    return;
  }
  publish(m, msg->header.stamp, tf.odometry);
}

void Node::step(const sensor_msgs::LaserScan::ConstPtr& msg, const ScanTransforms& tf) {
  if (!readyToStep("scan")) return;
  robot::ShellScan s{toLaserScan(*msg, tf.mount, scan_sub_.getTopic()), tf.odometry};
  robot::PoseMessage m;
  try {
    m = port_.addScan(s);
  } catch (const std::exception& e) {  // a reading the sensor stage cannot use
    if (wallThrottle(last_drop_log_, 1.0)) {
      ROS_WARN("pm_localize_node: scan at %.6f dropped: %s", msg->header.stamp.toSec(), e.what());
    }
    return;
  }
  publish(m, msg->header.stamp, tf.odometry);
}

void Node::publish(const robot::PoseMessage& m, const ros::Time& stamp, const Pose2D& odometry) {
  if (!m.pose_valid) smoother_.reset();  // the first pose after INITIALISING or LOST: as it is
  if (m.pose_valid) {
    geometry_msgs::PoseWithCovarianceStamped p;
    p.header.stamp = stamp;
    p.header.frame_id = params_.global_frame_id;
    p.pose = toPoseWithCovariance(m.pose, m.covariance);
    pose_pub_.publish(p);
    if (params_.tf_broadcast) {
      // Future-dated as AMCL does, so a consumer at the next scan's stamp finds it.
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp + ros::Duration(params_.transform_tolerance);
      t.header.frame_id = params_.global_frame_id;
      t.child_frame_id = params_.odom_frame_id;
      t.transform = toTransform(smoother_.update(stamp.toSec(), globalToOdom(m.pose, odometry)));
      tf_broadcaster_.sendTransform(t);
    }
  }
  const std::vector<Pose2D> hyps = port_.hypotheses();
  if (!hyps.empty()) {
    geometry_msgs::PoseArray a;
    a.header.stamp = stamp;
    a.header.frame_id = params_.global_frame_id;
    for (const Pose2D& h : hyps)
      a.poses.push_back(mrpt::ros1bridge::toROS_Pose(mrpt::math::TPose2D(h.x, h.y, h.theta)));
    cloud_pub_.publish(a);
  }
  publishDiagnostics(m, stamp);
}

void Node::publishDiagnostics(const robot::PoseMessage& m, const ros::Time& stamp) {
  // On every change of state, else once a second.
  if (last_state_ == m.state && (stamp - last_diagnostics_).toSec() < 1.0) return;
  last_state_ = m.state;
  last_diagnostics_ = stamp;
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = stamp;
  diagnostic_msgs::DiagnosticStatus s;
  s.name = ros::this_node::getName() + ": localisation";
  s.hardware_id = "pm_localize";
  s.level = diagnosticLevel(m.state);
  s.message = robot::toString(m.state);
  s.values.push_back(keyValue("reason", m.reason));
  s.values.push_back(keyValue("pose_valid", m.pose_valid ? "true" : "false"));
  a.status.push_back(s);
  diag_pub_.publish(a);
}

std::optional<command::PoseWithCovariance> Node::checkedPose(
    const geometry_msgs::PoseWithCovarianceStamped& msg, const char* what) {
  std::string frame = msg.header.frame_id;
  if (!frame.empty() && frame[0] == '/') frame.erase(0, 1);
  if (frame != params_.global_frame_id) {
    ROS_WARN("pm_localize_node: %s refused: frame '%s', expected the global frame '%s'", what,
             msg.header.frame_id.c_str(), params_.global_frame_id.c_str());
    return std::nullopt;
  }
  const command::PoseWithCovariance p = fromPoseWithCovariance(msg.pose);
  const std::string bad = command::checkPose(p);
  if (!bad.empty()) {
    ROS_WARN("pm_localize_node: %s refused: %s", what, bad.c_str());
    return std::nullopt;
  }
  return p;
}

void Node::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
  const auto p = checkedPose(*msg, "initialpose");
  if (!p) return;
  const robot::CommandOutcome o = port_.apply(command::SetPose{*p});
  smoother_.reset();  // a pose an operator gave is broadcast as it is
  if (!o.accepted)
    ROS_WARN("pm_localize_node: initialpose refused: %s", o.why.c_str());
  else
    ROS_INFO("pm_localize_node: pose set to (%.3f, %.3f, %.4f)", p->pose.x, p->pose.y,
             p->pose.theta);
}

bool Node::onGlobalLocalization(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  const robot::CommandOutcome o = port_.apply(command::Relocalise{});
  if (!o.accepted) ROS_WARN("pm_localize_node: global_localization refused: %s", o.why.c_str());
  return o.accepted;
}

void Node::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  if (params_.first_map_only && map_received_) return;
  try {
    mapbuild::SourceGrid g = fromOccupancyGrid(*msg, mapbuild::BuildParams{}, map_sub_.getTopic());
    const robot::CommandOutcome o =
        port_.setMap(robot::ShellMap{std::move(g.occupancy), g.description}, std::nullopt);
    if (!o.accepted) ROS_ERROR("pm_localize_node: map refused: %s", o.why.c_str());
    map_received_ = map_received_ || o.accepted;
  } catch (const std::exception& e) {
    ROS_ERROR("pm_localize_node: map refused: %s", e.what());
  }
}

bool Node::onSetMap(nav_msgs::SetMap::Request& req, nav_msgs::SetMap::Response& res) {
  res.success = false;
  const auto pose = checkedPose(req.initial_pose, "set_map's initial_pose");
  if (!pose) return true;
  try {
    mapbuild::SourceGrid g = fromOccupancyGrid(req.map, mapbuild::BuildParams{}, "set_map");
    const robot::CommandOutcome o =
        port_.setMap(robot::ShellMap{std::move(g.occupancy), g.description}, *pose);
    smoother_.reset();
    if (!o.accepted) ROS_ERROR("pm_localize_node: set_map refused: %s", o.why.c_str());
    res.success = o.accepted;
  } catch (const std::exception& e) {
    ROS_ERROR("pm_localize_node: set_map refused: %s", e.what());
  }
  return true;
}

void Node::onImu(const sensor_msgs::Imu::ConstPtr& msg) {
  if (const auto h = compassHeading(*msg)) port_.addCompass(toSeconds(msg->header.stamp), *h);
}

void Node::saveLastPose() {
  const std::optional<robot::SavedPose> p = port_.lastPose();
  if (!p) return;
  private_nh_.setParam("initial_pose_x", p->pose.x);
  private_nh_.setParam("initial_pose_y", p->pose.y);
  private_nh_.setParam("initial_pose_a", p->pose.theta);
  private_nh_.setParam("initial_cov_xx", p->var_x);
  private_nh_.setParam("initial_cov_yy", p->var_y);
  private_nh_.setParam("initial_cov_aa", p->var_theta);
}

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop = true; }
}  // namespace

int runNode(int argc, char** argv, const PortFactory& make_port) {
  ros::init(argc, argv, "pm_localize", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh, private_nh("~");
  ReadParams read;
  try {
    read = readNodeParams(privateParams(private_nh));
  } catch (const ParamError& e) {
    ROS_ERROR("pm_localize_node: parameter %s/%s", ros::this_node::getName().c_str(), e.what());
    return 2;
  }
  for (const std::string& k : read.ignored) {
    ROS_WARN("pm_localize_node: AMCL's ~%s has no pm equivalent and is ignored (docs/ros.md)",
             k.c_str());
  }
  std::unique_ptr<robot::LocaliserPort> port;
  try {
    port = make_port(read.params);
  } catch (const std::exception& e) {
    ROS_ERROR("pm_localize_node: %s", e.what());
    return 1;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  {
    Node node(nh, private_nh, read.params, *port);
    while (ros::ok() && !g_stop) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.05));
    }
    node.saveLastPose();
  }
  ros::shutdown();
  return 0;
}

}  // namespace pm::ros1_node
