#pragma once
// The on-robot loop as an object (docs/robot.md, "The loop object"): open, then per cycle
// poll + endCycle, then close. pm-robot's runRobot drives it from a fixed-period timer;
// a middleware shell (the ROS node) opens it with an external feed and drives the same
// steps from its callbacks instead:
//
//   pm-robot (runRobot)               a shell (ROS node)            the loop object
//   start                             node start                    RobotLoop(config, options)
//   each period: poll(now)            scan callback                 scan(scan) -> message
//                                     odometry / tf                 odometry(t, pose)
//                                     imu                           compass(t, heading)
//   each period: endCycle(now, ..)    timer                         status(now_s) -> message
//   (command datagram, issue 24)      initialpose                   setPose(pose, covariance)
//   (command datagram, issue 24)      global_localization           relocalise(seed)
//   (command datagram, issue 24)      set_map                       switchMap(map, pose)
//   exit                              shutdown                      close()
//
// Every step goes through the one sensor stage the config chooses (pm/sensor_stage) and
// the RobotCore (the Localizer and the sensor health, no I/O); what is received is written
// to the session rawlog; publish() numbers a message and sends it to [udp_out] and the
// JSON-lines log. No ROS (or other middleware) type appears here.
//
// A shell fills a RobotConfig from its own parameters (`localize` from
// config::loadLocalizeConfig, `health`, `exploration`, `last_pose`, `output`; `file`
// names where they came from in messages) and opens the loop with external_feed and,
// for a map received in memory, OpenOptions::map. The object is not thread-safe: a shell
// whose callbacks run on several threads serialises its calls (one mutex around them).

#include <atomic>
#include <chrono>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "pm/common/pose.hpp"
#include "pm/command/verifier.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/robot/localiser_port.hpp"
#include "pm/robot/periodic.hpp"
#include "pm/robot/pose_message.hpp"
#include "pm/robot/robot_config.hpp"
#include "pm/robot/robot_core.hpp"
#include "pm/sensors/laser_scan.hpp"
#include "pm/sensors/lidar3d.hpp"

namespace pm::robot {

struct OpenOptions {
  // Start pose: none = the last saved pose ([last_pose] file) if there is one, else
  // global localisation; `global` ignores a saved pose.
  std::optional<Pose2D> init;
  std::optional<Eigen::Matrix3d> init_covariance;  // with init; none = [tracking] init_sigma_*
  // `init` is a pose restored from a previous run (the ROS node's initial_pose_*): matched
  // first, as the [last_pose] file's always is (StartPose::check_fit).
  bool init_restored = false;
  bool global = false;
  // Set from outside (a test, a shell, the signal handler) to stop: checked between the
  // stages of opening (map, log, devices, outputs) and between the steps of a cycle.
  std::atomic<bool>* stop = nullptr;
  // A middleware shell feeds the events itself (scan(), odometry(), ...): no replay,
  // live, UDP or serial source is opened and no pose datagram is sent ([robot] source and
  // [udp_out] are not used); [output] and [last_pose] still apply.
  bool external_feed = false;
  // With external_feed: whether compass headings will come (e.g. an IMU topic).
  bool compass_expected = false;
  // A map already in memory (e.g. received on a topic) instead of [robot] map.
  std::shared_ptr<const mapfile::MapData> map;
  std::string map_name;  // its name in messages ("" = [robot] map)
};

// Opening was stopped by a signal or a request (OpenOptions::stop) before it finished.
class OpenInterrupted : public std::runtime_error {
 public:
  OpenInterrupted() : std::runtime_error("stopped while starting") {}
};

class RobotLoop {
 public:
  using Clock = std::chrono::steady_clock;

  // open: everything that can fail at start fails here, before the first cycle: the map
  // and its checks against the config (sensor_stage::checkMap), the sensor stage, the
  // start pose, the replayed log, the devices and sockets, the output files. Throws
  // io::InputError / io::ConfigError / std::runtime_error naming what failed, or
  // OpenInterrupted. Progress lines go to `log`.
  RobotLoop(const RobotConfig& config, const OpenOptions& options, std::ostream& log);
  ~RobotLoop();  // close() if it was not called
  RobotLoop(const RobotLoop&) = delete;
  RobotLoop& operator=(const RobotLoop&) = delete;

  // --- pm-robot's cycle ---
  // poll: everything that arrived by `now` (USB events, UDP and serial odometry/compass
  // lines, at most kMaxDatagramsPerCycle datagrams, the replayed log's due events, the live
  // laser's scans, the servo's status, the live lidar's sweeps, the camera's newest
  // frame), each step published.
  // Returns whether a step was made.
  bool poll(Clock::time_point now);
  // A status message when no step came, the outputs flushed, the last pose saved when its
  // interval is up, the cycle's timing into the statistics.
  void endCycle(Clock::time_point now, bool stepped);
  void recordCycle(const PeriodicTimer::CycleEnd& end);
  // The replayed log is played to its end ([replay] exit_at_end).
  bool replayFinished() const;
  // Why the replayed log broke off ("" when it is whole): everything before the cut is
  // replayed, and pm-robot then exits with 3, as pm-localize does for a cut log.
  const std::string& replayError() const;
  // The statistics (on exit and on SIGUSR1).
  void report() const;
  // Flushes and closes the outputs, saves the last pose, prints the statistics. Once.
  void close();

  // --- the steps (poll calls them; a shell calls them from its callbacks) ---
  // Source time of `now`: the log's time in a replay, Unix time otherwise.
  double sourceTime(Clock::time_point now) const;
  void odometry(double t, const Pose2D& odometry);  // cumulative odometry pose
  void compass(double t, double heading_rad);
  // One step when scans are the stage's steps (nullopt otherwise, e.g. with the camera:
  // the scan is still recorded). `measured_tilt_rad`: a live tilting laser's servo tilt.
  // Throws sensor_stage::StageError for a reading the stage cannot use.
  std::optional<PoseMessage> scan(const sensors::LaserScan& scan,
                                  std::optional<double> measured_tilt_rad = std::nullopt);
  // One step when a 3D lidar's sweeps are the stage's steps ([lidar3d]; nullopt otherwise).
  // A sweep without odometry gets the odometry of the last second given to odometry(),
  // for its deskew (pm/sensors/lidar3d.hpp).
  std::optional<PoseMessage> sweep(sensors::PointSweep sweep);
  // One step when images are the stage's steps (nullopt otherwise). Throws StageError.
  std::optional<PoseMessage> image(double t, const cv::Mat& bgr);
  // The message for `now_s` when no step came (health on the source clock).
  PoseMessage status(double now_s) const;
  // Numbers the message, sends it to [udp_out] (not with an external feed), appends it to
  // the JSON-lines log, and reports a change of state on `log`.
  void publish(PoseMessage message);

  // --- runtime commands (issue 24): the belief changes at once ---
  void setPose(const Pose2D& pose, const std::optional<Eigen::Matrix3d>& covariance = {});
  void relocalise(std::optional<Pose2D> seed = {});
  // Another .pmmap of the site: loaded and checked against the config first, so a bad
  // file (io::InputError) leaves the current map in use. With `pose` tracking starts
  // there, else global localisation.
  void switchMap(const std::string& pmmap, std::optional<Pose2D> pose = {});
  void switchMap(std::shared_ptr<const mapfile::MapData> map, const std::string& name,
                 std::optional<Pose2D> pose = {});
  // One command as the command datagram carries it (pm/command; pm-robot's [command_in],
  // the ROS node's services): applied at once and, when accepted, written to the session
  // rawlog and the JSON-lines log (encodeDatagram with `counter`), so a replay sees it. A
  // SWITCH_MAP by name takes the path from [maps]. Refused, with why, for an unknown map
  // name, a map that cannot be used (the current one stays), a pose the core refuses.
  CommandOutcome apply(const command::Command& c, std::uint64_t counter = 0);
  // The command input's port ([command_in] port 0: the kernel's choice); 0 without one.
  std::uint16_t commandPort() const;
  const command::CommandCounters* commandCounters() const;  // null without [command_in]

  const RobotCore& core() const;
  const mapfile::MapData& map() const;
  const std::string& mapName() const;
  std::uint64_t published() const;  // messages published so far (the next sequence number)

  // Input datagrams taken from a UDP socket in one cycle; the rest wait for the next one
  // (a flood cannot hold a cycle).
  static constexpr std::size_t kMaxDatagramsPerCycle = 64;

 private:
  bool pollReplay(Clock::time_point now);
  bool pollLaser(Clock::time_point now);
  bool pollLidar(Clock::time_point now);
  void replayCommand(const replay::ReplayEvent& e);
  bool pollCamera(double now_s);
  bool stopRequested() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RunOptions {
  OpenOptions open;
  double duration_s = 0.0;  // > 0: stop after this long (wall clock)
  bool install_signal_handlers = true;
};

// pm-robot: open, then per period poll + endCycle until the replay ends, --duration is
// over or a stop is requested, then close. SIGINT/SIGTERM stop it at any stage (a second
// one ends the process at once); SIGUSR1 prints the statistics. 0 on a clean stop (also
// when stopped while starting), 3 after replaying a log that broke off; when it cannot
// start (a bad map, log, address or device) the exception propagates to the caller,
// which prints it and exits with 1.
int runRobot(const RobotConfig& config, const RunOptions& options, std::ostream& err);

}  // namespace pm::robot
