#include "pm/robot/pose_message.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace pm::robot {
namespace {

constexpr char kMagic[4] = {'P', 'M', 'R', 'P'};

// Explicit little-endian, so the wire format does not depend on the host.
void putU64(std::string& out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
}
std::uint64_t getU64(const std::string& in, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<unsigned char>(in[at + i])) << (8 * i);
  return v;
}
void putF64(std::string& out, std::size_t at, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, 8);
  putU64(out, at, v);
}
double getF64(const std::string& in, std::size_t at) {
  const std::uint64_t v = getU64(in, at);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

const char* toString(RobotState s) {
  switch (s) {
    case RobotState::kInitialising: return "INITIALISING";
    case RobotState::kTracking: return "TRACKING";
    case RobotState::kPredictOnly: return "PREDICT_ONLY";
    case RobotState::kLost: return "LOST";
  }
  return "?";
}

std::optional<RobotState> robotStateFromString(const std::string& s) {
  for (const RobotState r : {RobotState::kInitialising, RobotState::kTracking,
                             RobotState::kPredictOnly, RobotState::kLost}) {
    if (s == toString(r)) return r;
  }
  return std::nullopt;
}

std::string encodeBinary(const PoseMessage& m) {
  const std::string reason = m.reason.substr(0, PoseMessage::kMaxReasonBytes);
  std::string out(PoseMessage::kHeaderBytes, '\0');
  std::memcpy(&out[0], kMagic, 4);
  out[4] = static_cast<char>(PoseMessage::kVersion);
  out[5] = static_cast<char>(m.state);
  out[6] = static_cast<char>((m.pose_valid ? 1 : 0) | (m.predicted ? 2 : 0) |
                             (m.command_valid ? 4 : 0));
  out[7] = static_cast<char>(reason.size());
  putU64(out, 8, m.sequence);
  putF64(out, 16, m.stamp_s);
  putF64(out, 24, m.pose_t_s);
  putF64(out, 32, m.pose.x);
  putF64(out, 40, m.pose.y);
  putF64(out, 48, m.pose.theta);
  const Eigen::Matrix3d& P = m.covariance;
  const double cov[6] = {P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2)};
  for (int i = 0; i < 6; ++i) putF64(out, 56 + 8 * i, cov[i]);
  putF64(out, 104, m.command_v_mps);
  putF64(out, 112, m.command_w_radps);
  return out + reason;
}

std::optional<PoseMessage> decodeBinary(const std::string& b, std::string* why) {
  const auto fail = [why](const std::string& w) -> std::optional<PoseMessage> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (b.size() < PoseMessage::kHeaderBytes) {
    return fail("datagram of " + std::to_string(b.size()) + " bytes, the header alone is " +
                std::to_string(PoseMessage::kHeaderBytes));
  }
  if (std::memcmp(b.data(), kMagic, 4) != 0) return fail("magic is not 'PMRP'");
  if (static_cast<unsigned char>(b[4]) != PoseMessage::kVersion) {
    return fail("version " + std::to_string(static_cast<unsigned char>(b[4])) +
                ", this reader knows version 1");
  }
  const auto state = static_cast<unsigned char>(b[5]);
  if (state > 3) return fail("state " + std::to_string(state) + " is not 0..3");
  const auto flags = static_cast<unsigned char>(b[6]);
  if (flags & ~7u) return fail("unknown flag bits");
  const std::size_t len = static_cast<unsigned char>(b[7]);
  if (b.size() != PoseMessage::kHeaderBytes + len) {
    return fail("datagram of " + std::to_string(b.size()) + " bytes, header says " +
                std::to_string(PoseMessage::kHeaderBytes + len));
  }
  PoseMessage m;
  m.state = static_cast<RobotState>(state);
  m.pose_valid = flags & 1;
  m.predicted = flags & 2;
  m.command_valid = flags & 4;
  m.sequence = getU64(b, 8);
  m.stamp_s = getF64(b, 16);
  m.pose_t_s = getF64(b, 24);
  m.pose = {getF64(b, 32), getF64(b, 40), getF64(b, 48)};
  double c[6];
  for (int i = 0; i < 6; ++i) c[i] = getF64(b, 56 + 8 * i);
  m.covariance << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  m.command_v_mps = getF64(b, 104);
  m.command_w_radps = getF64(b, 112);
  for (std::size_t at = 16; at < PoseMessage::kHeaderBytes; at += 8) {
    if (!std::isfinite(getF64(b, at))) return fail("non-finite number at byte " + std::to_string(at));
  }
  m.reason = b.substr(PoseMessage::kHeaderBytes);
  return m;
}

std::string encodeCommandJson(double t_s, const std::string& datagram_body) {
  return R"({"v":1,"command":)" + jsonString(datagram_body) + ",\"t\":" + num(t_s) + "}";
}

std::string encodeJson(const PoseMessage& m) {
  const Eigen::Matrix3d& P = m.covariance;
  std::string o = R"({"v":1,"seq":)" + std::to_string(m.sequence) + ",\"stamp\":" + num(m.stamp_s) +
                  R"(,"state":")" + toString(m.state) + R"(","reason":)" +
                  jsonString(m.reason.substr(0, PoseMessage::kMaxReasonBytes)) +
                  ",\"pose_valid\":" + (m.pose_valid ? "true" : "false") +
                  ",\"predicted\":" + (m.predicted ? "true" : "false");
  if (m.pose_valid) {
    o += ",\"pose_t\":" + num(m.pose_t_s) + ",\"x\":" + num(m.pose.x) + ",\"y\":" + num(m.pose.y) +
         ",\"theta\":" + num(m.pose.theta) + ",\"cov\":[" + num(P(0, 0)) + "," + num(P(0, 1)) +
         "," + num(P(0, 2)) + "," + num(P(1, 1)) + "," + num(P(1, 2)) + "," + num(P(2, 2)) + "]";
  }
  if (m.command_valid) {
    o += R"(,"cmd":{"v":)" + num(m.command_v_mps) + R"(,"w":)" + num(m.command_w_radps) + "}";
  }
  return o + "}";
}

}  // namespace pm::robot
