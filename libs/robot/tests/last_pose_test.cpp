// The saved last pose: written atomically, read back exactly, bad files named.
#include <gtest/gtest.h>

#include "pm/io/error.hpp"
#include "pm/robot/last_pose.hpp"
#include "pm_test_util.hpp"

namespace pm::robot {
namespace {

TEST(LastPose, RoundTripAndNoTemporaryLeft) {
  const std::string dir = test::makeTempDir("lastpose");
  SavedPose p;
  p.t_s = 1234.5678901234;
  p.pose = {12.345678901234567, -3.25, 2.5};
  p.var_x = 0.01;
  p.var_y = 0.02;
  p.var_theta = 0.003;
  saveLastPose(dir + "/last.pose", p);
  saveLastPose(dir + "/last.pose", p);  // replaced whole
  EXPECT_EQ(test::listDir(dir).size(), 1u);
  const auto q = loadLastPose(dir + "/last.pose");
  ASSERT_TRUE(q);
  EXPECT_EQ(q->t_s, p.t_s);
  EXPECT_EQ(q->pose.x, p.pose.x);
  EXPECT_EQ(q->pose.theta, p.pose.theta);
  EXPECT_EQ(q->var_theta, p.var_theta);
  EXPECT_FALSE(loadLastPose(dir + "/missing.pose"));
}

TEST(LastPose, BadFilesAreNamed) {
  const std::string dir = test::makeTempDir("lastpose");
  const std::string f = dir + "/bad.pose";
  test::writeFile(f, "something else\n");
  EXPECT_NE(test::thrownMessage<io::InputError>([&] { loadLastPose(f); }).find(f + ":line 1"),
            std::string::npos);
  test::writeFile(f, "pm-robot last pose v1\n1 2 3\n");
  EXPECT_NE(test::thrownMessage<io::InputError>([&] { loadLastPose(f); }).find("7 finite numbers"),
            std::string::npos);
  test::writeFile(f, "pm-robot last pose v1\n1 2 3 4 5 6 7 8\n");
  EXPECT_NE(test::thrownMessage<io::InputError>([&] { loadLastPose(f); }).find("unexpected '8'"),
            std::string::npos);
  test::writeFile(f, "pm-robot last pose v1\n1 2 3 4 -5 6 7\n");
  EXPECT_NE(test::thrownMessage<io::InputError>([&] { loadLastPose(f); }).find("negative"),
            std::string::npos);
}

}  // namespace
}  // namespace pm::robot
