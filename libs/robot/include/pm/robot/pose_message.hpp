#pragma once
// The pose datagram pm-robot publishes every cycle (docs/robot.md, "UDP output"): pose,
// covariance, state and its reason, the exploration command, a sequence number and two
// timestamps. Version 1, binary (little-endian, fixed 120-byte header + reason text) or
// one JSON object. Encoding and decoding only, no sockets.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "pm/common/pose.hpp"

namespace pm::robot {

// What the pose consumer is told about the estimate (METHOD §3-4 plus the sensor health
// pm-robot adds): PREDICT_ONLY = odometry only (a rejected match or a silent laser).
enum class RobotState : std::uint8_t { kInitialising = 0, kTracking = 1, kPredictOnly = 2, kLost = 3 };
const char* toString(RobotState s);  // "INITIALISING", "TRACKING", "PREDICT_ONLY", "LOST"
std::optional<RobotState> robotStateFromString(const std::string& s);

struct PoseMessage {
  static constexpr std::uint8_t kVersion = 1;
  static constexpr std::size_t kHeaderBytes = 120;
  static constexpr std::size_t kMaxReasonBytes = 255;

  std::uint64_t sequence = 0;  // +1 per datagram sent, from 0 at start
  double stamp_s = 0.0;        // when it was sent, on the source clock (see docs/robot.md)
  double pose_t_s = 0.0;       // the time the pose refers to (last scan, or last odometry)
  RobotState state = RobotState::kInitialising;
  bool pose_valid = false;     // false: x, y, theta, covariance carry no meaning
  bool predicted = false;      // pose moved on by odometry since the last scan
  bool command_valid = false;  // exploration command present (INITIALISING, no compass)
  Pose2D pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, theta), m and rad
  double command_v_mps = 0.0;     // forward speed
  double command_w_radps = 0.0;   // turn rate, counter-clockwise positive
  std::string reason;             // why the state is what it is; cut to 255 bytes
};

// 120 + reason bytes. Layout in docs/robot.md.
std::string encodeBinary(const PoseMessage& m);
// std::nullopt for anything that is not a complete, valid version-1 datagram; `why` then
// says what was wrong (size, magic, version, state, non-finite number).
std::optional<PoseMessage> decodeBinary(const std::string& bytes, std::string* why = nullptr);

// One line of JSON without a newline: {"v":1,"seq":..,...} (keys in docs/robot.md).
// Numbers with 17 significant digits, so a JSON reader gets the same doubles back.
std::string encodeJson(const PoseMessage& m);
// An accepted runtime command for the JSON-lines log, beside the messages:
//   {"v":1,"command":"PMCMD1 7 SET_POSE ...","t":976052860.1}
// (the datagram's body without its tag; t: the source time it took effect).
std::string encodeCommandJson(double t_s, const std::string& datagram_body);

}  // namespace pm::robot
