// The pose datagram: the byte layout documented in docs/robot.md, checked byte by byte
// on a hand-made message; decode rejects every malformed datagram.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "pm/robot/pose_message.hpp"

namespace pm::robot {
namespace {

PoseMessage sample() {
  PoseMessage m;
  m.sequence = 0x0102030405060708ull;
  m.stamp_s = 1.5;
  m.pose_t_s = 1.25;
  m.state = RobotState::kPredictOnly;
  m.pose_valid = true;
  m.predicted = true;
  m.pose = {1.0, -2.0, 0.5};
  m.covariance << 0.01, 0.002, 0.003, 0.002, 0.02, 0.004, 0.003, 0.004, 0.03;
  m.reason = "no laser scan for 0.6 s";
  return m;
}

double f64At(const std::string& b, std::size_t at) {
  // Little-endian by hand, independent of the encoder's helpers.
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  double d;
  std::memcpy(&d, &v, 8);
  return d;
}

TEST(PoseMessage, BinaryLayoutIsTheDocumentedOne) {
  const std::string b = encodeBinary(sample());
  ASSERT_EQ(b.size(), 120u + 23u);
  EXPECT_EQ(b.substr(0, 4), "PMRP");
  EXPECT_EQ(b[4], 1);     // version
  EXPECT_EQ(b[5], 2);     // PREDICT_ONLY
  EXPECT_EQ(b[6], 1 | 2); // pose_valid | predicted
  EXPECT_EQ(b[7], 23);    // reason length
  // Sequence 0x0102030405060708, little-endian: 08 07 06 05 04 03 02 01.
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<unsigned char>(b[8 + i]), 8 - i);
  EXPECT_EQ(f64At(b, 16), 1.5);
  EXPECT_EQ(f64At(b, 24), 1.25);
  EXPECT_EQ(f64At(b, 32), 1.0);
  EXPECT_EQ(f64At(b, 40), -2.0);
  EXPECT_EQ(f64At(b, 48), 0.5);
  // Upper triangle xx, xy, xt, yy, yt, tt.
  const double cov[6] = {0.01, 0.002, 0.003, 0.02, 0.004, 0.03};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(f64At(b, 56 + 8 * i), cov[i]);
  EXPECT_EQ(b.substr(120), "no laser scan for 0.6 s");
}

TEST(PoseMessage, RoundTrip) {
  PoseMessage m = sample();
  m.command_valid = true;
  m.command_v_mps = 0.2;
  m.command_w_radps = -0.5;
  const auto d = decodeBinary(encodeBinary(m));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->sequence, m.sequence);
  EXPECT_EQ(d->state, m.state);
  EXPECT_TRUE(d->pose_valid && d->predicted && d->command_valid);
  EXPECT_EQ(d->pose.x, 1.0);
  EXPECT_EQ(d->covariance, m.covariance);
  EXPECT_EQ(d->command_w_radps, -0.5);
  EXPECT_EQ(d->reason, m.reason);
}

TEST(PoseMessage, ReasonIsCutTo255Bytes) {
  PoseMessage m = sample();
  m.reason = std::string(400, 'r');
  const std::string b = encodeBinary(m);
  EXPECT_EQ(b.size(), 120u + 255u);
  EXPECT_EQ(decodeBinary(b)->reason.size(), 255u);
}

TEST(PoseMessage, DecodeRejectsMalformedDatagrams) {
  const std::string good = encodeBinary(sample());
  std::string why;
  EXPECT_FALSE(decodeBinary(good.substr(0, 119), &why));
  EXPECT_NE(why.find("header"), std::string::npos) << why;
  EXPECT_FALSE(decodeBinary(good + "x", &why));  // length disagrees with the header
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_FALSE(decodeBinary(bad, &why));
  EXPECT_NE(why.find("magic"), std::string::npos);
  bad = good;
  bad[4] = 2;
  EXPECT_FALSE(decodeBinary(bad, &why));
  EXPECT_NE(why.find("version"), std::string::npos);
  bad = good;
  bad[5] = 4;
  EXPECT_FALSE(decodeBinary(bad, &why));
  bad = good;
  bad[6] = 8;
  EXPECT_FALSE(decodeBinary(bad, &why));
  PoseMessage nan = sample();
  nan.pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(decodeBinary(encodeBinary(nan), &why));
  EXPECT_NE(why.find("byte 32"), std::string::npos) << why;
}

TEST(PoseMessage, RandomBytesNeverDecodeOrCrash) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 400);
  int decoded = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string b(static_cast<std::size_t>(len(rng)), '\0');
    for (char& c : b) c = static_cast<char>(byte(rng));
    decoded += decodeBinary(b).has_value();
  }
  EXPECT_EQ(decoded, 0);  // the 4-byte magic alone makes a random hit ~1e-10 per try
}

TEST(PoseMessage, JsonIsTheDocumentedObject) {
  PoseMessage m;
  m.sequence = 42;
  m.stamp_s = 10.5;
  m.pose_t_s = 10.25;
  m.state = RobotState::kTracking;
  m.pose_valid = true;
  m.pose = {1.5, -2.25, 0.125};
  m.covariance << 0.25, 0, 0, 0, 0.5, 0, 0, 0, 0.0625;
  m.reason = "say \"hi\"";
  EXPECT_EQ(encodeJson(m),
            "{\"v\":1,\"seq\":42,\"stamp\":10.5,\"state\":\"TRACKING\",\"reason\":"
            "\"say \\\"hi\\\"\",\"pose_valid\":true,\"predicted\":false,\"pose_t\":10.25,"
            "\"x\":1.5,\"y\":-2.25,\"theta\":0.125,\"cov\":[0.25,0,0,0.5,0,0.0625]}");
  m.pose_valid = false;
  m.state = RobotState::kInitialising;
  m.command_valid = true;
  m.command_v_mps = 0.25;
  m.reason = "";
  EXPECT_EQ(encodeJson(m),
            "{\"v\":1,\"seq\":42,\"stamp\":10.5,\"state\":\"INITIALISING\",\"reason\":\"\","
            "\"pose_valid\":false,\"predicted\":false,\"cmd\":{\"v\":0.25,\"w\":0}}");
}

TEST(PoseMessage, StateNames) {
  EXPECT_STREQ(toString(RobotState::kPredictOnly), "PREDICT_ONLY");
  EXPECT_EQ(robotStateFromString("LOST"), RobotState::kLost);
  EXPECT_FALSE(robotStateFromString("lost"));
}

}  // namespace
}  // namespace pm::robot
