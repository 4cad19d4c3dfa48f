#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include "pm/carmen/carmen.hpp"
#include "pm/io/error.hpp"
#include "pm_test_util.hpp"

namespace pm::carmen {
namespace {

using io::InputError;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::string flaserLine(int n, double range, double ts) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(range + 0.01 * i);
  s += " 1.5 -2.0 0.25 1.0 -2.5 0.2 " + std::to_string(ts) + " host " + std::to_string(ts + 0.5);
  return s + "\n";
}

std::string odomLine(double x, double ts) {
  return "ODOM " + std::to_string(x) + " 0.5 -0.1 0.3 0.05 0 " + std::to_string(ts) + " nohost " +
         std::to_string(ts + 0.5) + "\n";
}

TEST(Carmen, ParsesOdomAndFlaserFields) {
  const std::string text = "# comment line\n" + odomLine(1.25, 100.0) + flaserLine(180, 2.0, 100.1);
  const CarmenLog log = parseCarmenLog(text, "mem.log");
  EXPECT_EQ(log.error, "");
  EXPECT_EQ(log.file, "mem.log");
  EXPECT_EQ(log.lines_read, 3u);
  ASSERT_EQ(log.odometry.size(), 1u);
  ASSERT_EQ(log.lasers.size(), 1u);
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.records[0].type, CarmenRecord::Type::kOdom);
  EXPECT_EQ(log.records[1].type, CarmenRecord::Type::kLaser);
  EXPECT_EQ(log.records[1].index, 0u);

  const CarmenOdom& o = log.odometry[0];
  EXPECT_DOUBLE_EQ(o.x, 1.25);
  EXPECT_DOUBLE_EQ(o.y, 0.5);
  EXPECT_DOUBLE_EQ(o.theta, -0.1);
  EXPECT_DOUBLE_EQ(o.tv, 0.3);
  EXPECT_DOUBLE_EQ(o.rv, 0.05);
  EXPECT_DOUBLE_EQ(o.accel, 0.0);
  EXPECT_DOUBLE_EQ(o.ipc_ts, 100.0);
  EXPECT_DOUBLE_EQ(o.logger_ts, 100.5);
  EXPECT_EQ(o.line, 2u);

  const CarmenLaser& l = log.lasers[0];
  EXPECT_EQ(l.kind, CarmenLaser::Kind::kFront);
  EXPECT_EQ(l.type_name, "FLASER");
  ASSERT_EQ(l.ranges.size(), 180u);
  EXPECT_FLOAT_EQ(l.ranges[0], 2.0f);
  EXPECT_FLOAT_EQ(l.ranges[179], 3.79f);
  EXPECT_DOUBLE_EQ(l.laser_pose.x, 1.5);
  EXPECT_DOUBLE_EQ(l.laser_pose.y, -2.0);
  EXPECT_DOUBLE_EQ(l.laser_pose.theta, 0.25);
  EXPECT_DOUBLE_EQ(l.robot_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(l.robot_pose.y, -2.5);
  EXPECT_DOUBLE_EQ(l.robot_pose.theta, 0.2);
  EXPECT_DOUBLE_EQ(l.ipc_ts, 100.1);
  EXPECT_DOUBLE_EQ(l.logger_ts, 100.6);
  EXPECT_EQ(l.line, 3u);
  EXPECT_NEAR(l.fov_rad, 180.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.angle_start_rad, -90.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.angle_step_rad, 1.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(l.range_max_m, CarmenReadOptions{}.default_range_max_m);
}

TEST(Carmen, DefaultGeometryFromBeamCount) {
  struct Case {
    std::size_t n;
    double step_deg;
  };
  for (const Case c : {Case{180, 1.0}, Case{360, 0.5}, Case{361, 0.5}, Case{181, 1.0},
                       Case{720, 0.25}, Case{721, 0.25}}) {
    double start = 0, step = 0, fov = 0;
    carmenDefaultGeometry(c.n, start, step, fov);
    EXPECT_NEAR(step, c.step_deg * kDeg, 1e-12) << c.n;
    EXPECT_NEAR(start, -90.0 * kDeg, 1e-12) << c.n;
    EXPECT_NEAR(fov, 180.0 * kDeg, 1e-12) << c.n;
  }
  // 361 beams reach exactly +90 deg with the last one.
  double start = 0, step = 0, fov = 0;
  carmenDefaultGeometry(361, start, step, fov);
  EXPECT_NEAR(start + 360 * step, 90.0 * kDeg, 1e-12);
}

TEST(Carmen, ParamResolutionAndMaxRangeOverride) {
  const std::string text =
      "PARAM laser_front_laser_resolution 0.5 nohost 0\n"
      "PARAM robot_front_laser_max 50.0 1.0 host 1.0\n" +
      flaserLine(180, 1.0, 5.0);
  const CarmenLog log = parseCarmenLog(text, "p.log");
  ASSERT_EQ(log.error, "");
  ASSERT_EQ(log.lasers.size(), 1u);
  EXPECT_EQ(log.params.at("laser_front_laser_resolution"), "0.5");
  const CarmenLaser& l = log.lasers[0];
  EXPECT_NEAR(l.angle_step_rad, 0.5 * kDeg, 1e-12);
  EXPECT_NEAR(l.fov_rad, 90.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.angle_start_rad, -45.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(l.range_max_m, 50.0);
}

TEST(Carmen, ParamFovOverride) {
  std::string rlaser = flaserLine(101, 1.0, 5.0);
  rlaser.replace(0, 6, "RLASER");
  const std::string text = "PARAM laser_rear_laser_fov 100 nohost 0\n" + rlaser;
  const CarmenLog log = parseCarmenLog(text, "p.log");
  ASSERT_EQ(log.error, "");
  ASSERT_EQ(log.lasers.size(), 1u);
  const CarmenLaser& l = log.lasers[0];
  EXPECT_EQ(l.kind, CarmenLaser::Kind::kRear);
  EXPECT_EQ(l.type_name, "RLASER");
  EXPECT_NEAR(l.fov_rad, 100.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.angle_step_rad, 1.0 * kDeg, 1e-12);
  EXPECT_NEAR(l.angle_start_rad, -50.0 * kDeg, 1e-12);
  // Pose fields are taken as written (no added pi for the rear laser).
  EXPECT_DOUBLE_EQ(l.laser_pose.theta, 0.25);
}

TEST(Carmen, RobotLaserAndRawLaserCarryTheirGeometry) {
  const std::string text =
      "ROBOTLASER1 0 -1.5 3.0 0.75 30.0 0.01 0 5 1 2 3 4 5 2 100 200 "
      "1 2 0.5 0.9 2 0.4 0.1 0.2 0.3 0.4 0.5 10.0 host 10.5\n"
      "RAWLASER2 0 -2.0 4.0 1.0 20.0 0.01 0 5 1 2 3 4 5 0 11.0 host 11.5\n";
  const CarmenLog log = parseCarmenLog(text, "r.log");
  ASSERT_EQ(log.error, "");
  ASSERT_EQ(log.lasers.size(), 2u);
  const CarmenLaser& r = log.lasers[0];
  EXPECT_EQ(r.kind, CarmenLaser::Kind::kRobotLaser);
  EXPECT_EQ(r.type_name, "ROBOTLASER1");
  EXPECT_DOUBLE_EQ(r.angle_start_rad, -1.5);
  EXPECT_DOUBLE_EQ(r.fov_rad, 3.0);
  EXPECT_DOUBLE_EQ(r.angle_step_rad, 0.75);
  EXPECT_DOUBLE_EQ(r.range_max_m, 30.0);
  EXPECT_EQ(r.ranges, (std::vector<float>{1, 2, 3, 4, 5}));
  EXPECT_DOUBLE_EQ(r.laser_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(r.laser_pose.theta, 0.5);
  EXPECT_DOUBLE_EQ(r.robot_pose.x, 0.9);
  EXPECT_DOUBLE_EQ(r.robot_pose.theta, 0.4);
  EXPECT_DOUBLE_EQ(r.ipc_ts, 10.0);
  EXPECT_DOUBLE_EQ(r.logger_ts, 10.5);
  const CarmenLaser& w = log.lasers[1];
  EXPECT_EQ(w.kind, CarmenLaser::Kind::kRawLaser);
  EXPECT_EQ(w.type_name, "RAWLASER2");
  EXPECT_DOUBLE_EQ(w.angle_start_rad, -2.0);
  EXPECT_DOUBLE_EQ(w.range_max_m, 20.0);
  EXPECT_DOUBLE_EQ(w.logger_ts, 11.5);
}

TEST(Carmen, TruncatedLastLineKeepsEarlierRecords) {
  std::string text = odomLine(0.0, 1.0) + flaserLine(180, 1.0, 1.1) + odomLine(0.1, 1.2);
  const std::string last = flaserLine(180, 1.0, 1.3);
  text += last.substr(0, last.size() / 2);  // cut mid-line, no newline
  const CarmenLog log = parseCarmenLog(text, "cut.log");
  EXPECT_EQ(log.odometry.size(), 2u);
  EXPECT_EQ(log.lasers.size(), 1u);
  EXPECT_EQ(log.records.size(), 3u);
  EXPECT_EQ(log.error.rfind("cut.log:4: FLASER", 0), 0u) << log.error;
  EXPECT_NE(log.error.find("truncated"), std::string::npos) << log.error;
}

TEST(Carmen, NanRangeStopsWithFileLine) {
  std::string bad = flaserLine(180, 1.0, 2.0);
  bad.replace(bad.find(" 1.050000"), 9, " nan");
  const std::string text = odomLine(0, 1) + bad + odomLine(0, 3);
  const CarmenLog log = parseCarmenLog(text, "nan.log");
  EXPECT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.lasers.size(), 0u);
  EXPECT_EQ(log.error.rfind("nan.log:2: FLASER field 7 (range)", 0), 0u) << log.error;
  EXPECT_NE(log.error.find("'nan'"), std::string::npos) << log.error;
}

TEST(Carmen, InfinityAndGarbageNumbersRejected) {
  for (const std::string word : {"inf", "-inf", "1e999", "1.0x", "", "0x10"}) {
    std::string line = odomLine(0, 1);
    line.replace(line.find(" 0.5 "), 5, word.empty() ? " " : " " + word + " ");
    const CarmenLog log = parseCarmenLog(line, "n.log");
    EXPECT_TRUE(log.odometry.empty()) << word;
    EXPECT_EQ(log.error.rfind("n.log:1: ODOM", 0), 0u) << word << ": " << log.error;
  }
}

TEST(Carmen, WrongBeamCountIsAnError) {
  std::string line = flaserLine(180, 1.0, 2.0);
  line.replace(0, 10, "FLASER 181");
  const CarmenLog log = parseCarmenLog(odomLine(0, 1) + line, "count.log");
  EXPECT_EQ(log.lasers.size(), 0u);
  EXPECT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.error.rfind("count.log:2: FLASER: expected 192 fields", 0), 0u) << log.error;
  EXPECT_NE(log.error.find("got 191"), std::string::npos) << log.error;

  const CarmenLog neg = parseCarmenLog("FLASER -3 1 2 3\n", "neg.log");
  EXPECT_EQ(neg.error.rfind("neg.log:1: FLASER field 1", 0), 0u) << neg.error;
  const CarmenLog huge = parseCarmenLog("FLASER 18446744073709551610 1 2 3\n", "h.log");
  EXPECT_EQ(huge.error.rfind("h.log:1: FLASER: too few fields", 0), 0u) << huge.error;
  const CarmenLog huge_robot =
      parseCarmenLog("ROBOTLASER1 0 0 1 1 1 0 0 18446744073709551610 1 2\n", "hr.log");
  EXPECT_EQ(huge_robot.error.rfind("hr.log:1: ROBOTLASER1: too few fields", 0), 0u)
      << huge_robot.error;
  // 2^64 - 1: a check of "n + 1 more fields" wraps to 0 and would pass (issue 13).
  for (const char* type : {"ROBOTLASER1", "RAWLASER1"}) {
    const CarmenLog max_robot = parseCarmenLog(
        std::string(type) + " 0 0 1 1 1 0 0 18446744073709551615 1 2\n", "max.log");
    EXPECT_EQ(max_robot.error.rfind("max.log:1: " + std::string(type) + ": too few fields", 0),
              0u)
        << max_robot.error;
  }
  const CarmenLog max_flaser = parseCarmenLog("FLASER 18446744073709551615 1 2 3\n", "mf.log");
  EXPECT_EQ(max_flaser.error.rfind("mf.log:1: FLASER: too few fields", 0), 0u) << max_flaser.error;
  const CarmenLog extra = parseCarmenLog("ODOM 1 2 3 4 5 6 7 host 8 9\n", "x.log");
  EXPECT_EQ(extra.error.rfind("x.log:1: ODOM: expected 10 fields", 0), 0u) << extra.error;
}

TEST(Carmen, UnknownMessagesIgnoredButCounted) {
  const std::string text = "SYNC tag\n" + odomLine(0, 1) +
                           "TRUEPOS 1 2 3 4 5 6 1.0 host 1.0\nNMEA-GGA 1 2 3\n"
                           "TRUEPOS 1 2 3 4 5 6 2.0 host 2.0\n\n   \n# c\n" +
                           flaserLine(360, 1.0, 2.5);
  const CarmenLog log = parseCarmenLog(text, "mix.log");
  EXPECT_EQ(log.error, "");
  EXPECT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.ignored.at("TRUEPOS"), 2u);
  EXPECT_EQ(log.ignored.at("NMEA-GGA"), 1u);
  EXPECT_EQ(log.ignored.at("SYNC"), 1u);
  EXPECT_EQ(log.lines_read, 9u);
  EXPECT_NEAR(log.lasers[0].angle_step_rad, 0.5 * kDeg, 1e-12);
  const std::string d = describe(log);
  EXPECT_NE(d.find("1 ODOM"), std::string::npos) << d;
  EXPECT_NE(d.find("2 TRUEPOS ignored"), std::string::npos) << d;
}

TEST(Carmen, NonMessageLineIsAnError) {
  const CarmenLog log = parseCarmenLog(odomLine(0, 1) + "3.5 garbage\n", "g.log");
  EXPECT_EQ(log.odometry.size(), 1u);
  EXPECT_EQ(log.error.rfind("g.log:2: expected a message name", 0), 0u) << log.error;
}

TEST(Carmen, ContinueAfterErrorsWhenAsked) {
  CarmenReadOptions opts;
  opts.stop_at_first_error = false;
  const std::string text = odomLine(0, 1) + "ODOM 1 2\n" + odomLine(0, 2) +
                           "ODOM nan 1 2 3 4 5 6 h 7\n" +
                           odomLine(0, 3);
  const CarmenLog log = parseCarmenLog(text, "c.log", opts);
  EXPECT_EQ(log.odometry.size(), 3u);
  EXPECT_EQ(log.error.rfind("c.log:2:", 0), 0u) << log.error;
  EXPECT_EQ(log.odometry[2].line, 5u);
}

TEST(Carmen, CrlfLineEndings) {
  std::string text = odomLine(0, 1) + flaserLine(180, 1.0, 2.0);
  for (std::size_t p = text.find('\n'); p != std::string::npos; p = text.find('\n', p + 2)) {
    text.insert(p, "\r");
  }
  const CarmenLog log = parseCarmenLog(text, "crlf.log");
  EXPECT_EQ(log.error, "");
  EXPECT_EQ(log.records.size(), 2u);
}

TEST(Carmen, ReadFileErrors) {
  const std::string dir = test::makeTempDir();
  EXPECT_THROW(readCarmenLog(dir + "/missing.clf"), InputError);
  test::writeFile(dir + "/empty.clf", "# only comments\nPARAM a b\n");
  const std::string msg =
      test::thrownMessage<InputError>([&] { readCarmenLog(dir + "/empty.clf"); });
  EXPECT_NE(msg.find("empty.clf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no ODOM or laser record"), std::string::npos) << msg;
  test::writeFile(dir + "/bad_first.clf", "ODOM 1 2\n");
  const std::string msg2 =
      test::thrownMessage<InputError>([&] { readCarmenLog(dir + "/bad_first.clf"); });
  EXPECT_NE(msg2.find("bad_first.clf:1"), std::string::npos) << msg2;

  test::writeFile(dir + "/ok.log", odomLine(0, 1));
  const CarmenLog ok = readCarmenLog(dir + "/ok.log");
  EXPECT_EQ(ok.file, dir + "/ok.log");
  EXPECT_EQ(ok.odometry.size(), 1u);
}

// A binary file renamed .clf (a PNG): the error quotes the bytes as \xNN, never raw, as
// every text reader of pm::io does (libs/io/tests/binary_input_test.cpp).
TEST(Carmen, BinaryBytesAreQuotedAsEscapes) {
  const std::string dir = test::makeTempDir("carmen_binary");
  const std::string png("\x89PNG", 4);
  test::writeFile(dir + "/image.clf", "FLASER 1 " + png + " 0 0 0 0 0 0 1 h 1\n");
  const std::string what =
      test::thrownMessage<InputError>([&] { readCarmenLog(dir + "/image.clf"); });
  EXPECT_NE(what.find("'\\x89PNG'"), std::string::npos) << what;
  for (const char c : what) EXPECT_TRUE(std::isprint(static_cast<unsigned char>(c))) << what;
}

TEST(Carmen, TimeOrderAndMatching) {
  const std::string raw_text = odomLine(0, 10) + flaserLine(4, 1.0, 9.0) + flaserLine(4, 2.0, 8.0) +
                               flaserLine(4, 3.0, 1000.0) + flaserLine(4, 4.0, 1000.001);
  const CarmenLog raw = parseCarmenLog(raw_text, "raw.log");
  ASSERT_EQ(raw.error, "");
  const std::vector<CarmenRecord> ordered = recordsInTimeOrder(raw);
  ASSERT_EQ(ordered.size(), 5u);
  EXPECT_EQ(ordered[0].type, CarmenRecord::Type::kLaser);
  EXPECT_EQ(ordered[0].index, 1u);
  EXPECT_EQ(ordered[1].index, 0u);
  EXPECT_EQ(ordered[2].type, CarmenRecord::Type::kOdom);

  // A corrected log printed with %g: 1000.501 and 1000.502 both print as "1000.5".
  const std::string cor_text =
      "FLASER 4 2 2.01 2.02 2.03 0 0 0 0 0 0 8.5 h 8.5\n"
      "FLASER 4 4 4.01 4.02 4.03 0 0 0 0 0 0 1000.5 h 1000.5\n"
      "FLASER 4 3 3.01 3.02 3.03 0 0 0 0 0 0 1000.5 h 1000.5\n"
      "FLASER 4 1 1 1 1 0 0 0 0 0 0 500 h 500\n";
  const CarmenLog cor = parseCarmenLog(cor_text, "cor.log");
  ASSERT_EQ(cor.error, "");
  const std::vector<std::size_t> m = matchLasersByLoggerTime(raw, cor);
  EXPECT_EQ(m, (std::vector<std::size_t>{1, 3, 2, kNoMatch}));
}

}  // namespace
}  // namespace pm::carmen
