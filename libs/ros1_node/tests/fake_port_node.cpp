// pm_localize_node's shell over a fake LocaliserPort, for the tests through a real master
// (node_ros_test.py): the port writes every call to the file named by the first argument
// and answers each scan with the pose kOffset (+) odometry, so the map -> odom published
// must be kOffset. The loop object replaces this port in the real node.
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "pm/ros1_node/node.hpp"

namespace {

const pm::Pose2D kOffset{1.0, -2.0, 0.3};

class FakePort : public pm::robot::LocaliserPort {
 public:
  explicit FakePort(const std::string& log, bool has_map) : log_(log), has_map_(has_map) {}

  pm::robot::PoseMessage addScan(const pm::robot::ShellScan& s) override {
    const Eigen::Vector3d m = s.scan.sensor_pose.translation();
    line("SCAN %.9f %.9f %.9f %.9f %.9f %.9f %zu", s.scan.t, s.odometry.x, s.odometry.y,
         s.odometry.theta, m.x(), m.y(), s.scan.ranges.size());
    pm::robot::PoseMessage out;
    out.state = pm::robot::RobotState::kTracking;
    out.pose_valid = true;
    out.pose_t_s = s.scan.t;
    out.pose = pm::compose(kOffset, s.odometry);
    out.covariance = Eigen::Vector3d(0.01, 0.02, 0.003).asDiagonal();
    last_ = pm::robot::SavedPose{s.scan.t, out.pose, 0.01, 0.02, 0.003};
    return out;
  }
  // The fake's steps are scans; a 3D lidar's sweeps are the loop port's (loop_node_ros_test).
  pm::robot::PoseMessage addSweep(const pm::robot::ShellSweep& s) override {
    line("SWEEP %.9f %zu", s.sweep.t, static_cast<std::size_t>(s.sweep.points.cols()));
    return {};
  }
  pm::robot::StepSensor steps() const override { return pm::robot::StepSensor::kScans; }
  void addCompass(double t, double h) override { line("COMPASS %.9f %.9f", t, h); }
  pm::robot::CommandOutcome apply(const pm::command::Command& c) override {
    if (const auto* s = std::get_if<pm::command::SetPose>(&c)) {
      const auto& p = s->pose;
      line("SET_POSE %.9f %.9f %.9f %.9f %.9f %.9f", p.pose.x, p.pose.y, p.pose.theta,
           p.covariance(0, 0), p.covariance(1, 1), p.covariance(2, 2));
    } else {
      line("%s", pm::command::verbOf(c));
      hypotheses_ = {{1, 2, 0}, {3, 4, 1}, {5, 6, 2}};
    }
    return {true, ""};
  }
  pm::robot::CommandOutcome setMap(pm::robot::ShellMap map,
                                   std::optional<pm::command::PoseWithCovariance> pose) override {
    const auto& g = map.occupancy.geometry;
    line("SET_MAP %d %d %.9f %zu %s", g.width, g.height, g.resolution,
         map.occupancy.count(pm::field::kOccupied),
         pose ? std::to_string(pose->pose.x).c_str() : "no-pose");
    has_map_ = true;
    return {true, ""};
  }
  bool hasMap() const override { return has_map_; }
  std::vector<pm::Pose2D> hypotheses() const override { return hypotheses_; }
  std::optional<pm::robot::SavedPose> lastPose() const override { return last_; }

 private:
  template <typename... A>
  void line(const char* fmt, A... a) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, a...);
    log_ << buf << "\n" << std::flush;
  }
  std::ofstream log_;
  bool has_map_;
  std::vector<pm::Pose2D> hypotheses_;
  std::optional<pm::robot::SavedPose> last_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pm_ros1_fake_node LOG_FILE [ROS arguments]\n");
    return 2;
  }
  const std::string log = argv[1];
  return pm::ros1_node::runNode(argc, argv, [&](const pm::ros1_node::NodeParams& p) {
    return std::make_unique<FakePort>(log, !p.use_map_topic);
  });
}
