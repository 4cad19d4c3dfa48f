#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pm/io/error.hpp"
#include "pm/io/tum.hpp"
#include "pm_test_util.hpp"

namespace pm::io {
namespace {

TEST(Tum, FormatThenParseRoundTrips) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-100.0, 100.0), ang(-3.1, 3.1);
  std::vector<TumPose> poses;
  for (int i = 0; i < 50; ++i) {
    poses.push_back({976052857.337284 + 0.1 * i, {pos(rng), pos(rng), ang(rng)}});
  }
  const std::vector<TumPose> back = parseTum(formatTum(poses, "t x y z qx qy qz qw"), "rt.tum");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(back[i].t, poses[i].t, 1e-6);  // microseconds survive at 1e9 s
    EXPECT_NEAR(back[i].pose.x, poses[i].pose.x, 1e-6);
    EXPECT_NEAR(back[i].pose.y, poses[i].pose.y, 1e-6);
    EXPECT_NEAR(pm::wrapAngle(back[i].pose.theta - poses[i].pose.theta), 0.0, 1e-8);
  }
}

TEST(Tum, FormatLineLayout) {
  const std::string s = formatTumLine({1234567890.123456, {1.5, -2.25, pm::kPi / 2}});
  EXPECT_EQ(s, "1234567890.123456 1.500000 -2.250000 0 0 0 0.707106781 0.707106781");
}

TEST(Tum, YawFromGeneralQuaternion) {
  // Rotation of 30 deg about z, written unnormalised (scale 2): yaw must still be 30 deg.
  const double h = pm::deg2rad(30.0) / 2;
  const std::string text = "# header\n\n5.0 1 2 3 0 0 " + std::to_string(2 * std::sin(h)) + " " +
                           std::to_string(2 * std::cos(h)) + "\n";
  const std::vector<TumPose> p = parseTum(text, "q.tum");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p[0].t, 5.0);
  EXPECT_NEAR(p[0].pose.theta, pm::deg2rad(30.0), 1e-6);
}

TEST(Tum, BadRowsNameTheLine) {
  struct Case {
    std::string row;
    std::string expected;
  };
  for (const Case& c : {Case{"1 2 3 4 5 6 7", "expected 8 fields"},
                        Case{"1 2 3 4 5 6 7 8 9", "expected 8 fields"},
                        Case{"1 2 nan 0 0 0 0 1", "field y is 'nan'"},
                        Case{"1 2 3 0 0 0 0 0", "quaternion"}}) {
    try {
      parseTum("# ok\n0 0 0 0 0 0 0 1\n" + c.row + "\n", "bad.tum");
      ADD_FAILURE() << c.row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.tum");
      EXPECT_EQ(e.place(), "3") << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
}

TEST(Tum, ReadFile) {
  const std::string path = test::makeTempDir() + "/traj.txt";
  test::writeFile(path, formatTum({{1.0, {1, 2, 0.5}}, {2.0, {3, 4, -0.5}}}));
  const std::vector<TumPose> p = readTum(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[1].pose.theta, -0.5, 1e-8);
  EXPECT_THROW(readTum(path + ".missing"), InputError);
}

}  // namespace
}  // namespace pm::io
