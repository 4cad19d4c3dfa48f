// pm_localize_node's parameters: AMCL's names and defaults, AMCL's parameters without a pm
// equivalent accepted and listed, every other name, a wrong type and a value out of range
// refused naming the parameter.
#include <gtest/gtest.h>

#include <algorithm>

#include "pm/common/params.hpp"
#include "pm/ros1_node/node_params.hpp"

namespace pm::ros1_node {
namespace {

ParamMap minimal() {
  return {{"config", std::string("configs/radish.ini")}, {"map_file", std::string("intel.pmmap")}};
}

std::string refusedKey(const ParamMap& m) {
  try {
    readNodeParams(m);
  } catch (const ParamError& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(NodeParams, AmclDefaults) {
  const ReadParams r = readNodeParams(minimal());
  EXPECT_EQ(r.params.global_frame_id, "map");
  EXPECT_EQ(r.params.odom_frame_id, "odom");
  EXPECT_EQ(r.params.base_frame_id, "base_link");
  EXPECT_TRUE(r.params.tf_broadcast);
  EXPECT_EQ(r.params.transform_tolerance, 0.1);
  EXPECT_FALSE(r.params.initial_pose);
  EXPECT_FALSE(r.params.use_map_topic);
  EXPECT_EQ(r.params.save_pose_rate, 0.5);
  EXPECT_TRUE(r.ignored.empty());
}

TEST(NodeParams, ReadsEveryParameter) {
  ParamMap m = minimal();
  m["global_frame_id"] = std::string("/world");
  m["odom_frame_id"] = std::string("odom_combined");
  m["base_frame_id"] = std::string("base_footprint");
  m["tf_broadcast"] = false;
  m["transform_tolerance"] = 1;  // an integer where a number is asked is fine
  m["use_map_topic"] = true;
  m["first_map_only"] = true;
  m["save_pose_rate"] = -1.0;
  m["use_imu"] = true;
  const NodeParams p = readNodeParams(m).params;
  EXPECT_EQ(p.global_frame_id, "world");  // tf2 frames carry no leading '/'
  EXPECT_EQ(p.odom_frame_id, "odom_combined");
  EXPECT_EQ(p.base_frame_id, "base_footprint");
  EXPECT_FALSE(p.tf_broadcast);
  EXPECT_EQ(p.transform_tolerance, 1.0);
  EXPECT_TRUE(p.use_map_topic && p.first_map_only && p.use_imu);
  EXPECT_EQ(p.save_pose_rate, -1.0);
}

TEST(NodeParams, InitialPoseFromAnyOfTheSixWithAmclsDefaultsForTheRest) {
  ParamMap m = minimal();
  m["initial_pose_x"] = 2.5;
  m["initial_pose_a"] = -1;
  const NodeParams p = readNodeParams(m).params;
  ASSERT_TRUE(p.initial_pose);
  EXPECT_EQ(p.initial_pose->pose.x, 2.5);
  EXPECT_EQ(p.initial_pose->pose.y, 0.0);
  EXPECT_EQ(p.initial_pose->pose.theta, -1.0);
  EXPECT_EQ(p.initial_pose->covariance(0, 0), 0.25);
  EXPECT_EQ(p.initial_pose->covariance(1, 1), 0.25);
  EXPECT_DOUBLE_EQ(p.initial_pose->covariance(2, 2), std::pow(kPi / 12, 2));
  EXPECT_EQ(p.initial_pose->covariance(0, 1), 0.0);
}

TEST(NodeParams, AmclParametersWithoutEquivalentAreListed) {
  ParamMap m = minimal();
  m["min_particles"] = 500;
  m["laser_model_type"] = std::string("likelihood_field");
  m["odom_alpha1"] = 0.2;
  m["force_update_after_initialpose"] = true;  // AMCL 1.17.3's
  const ReadParams r = readNodeParams(m);
  EXPECT_EQ(r.ignored, (std::vector<std::string>{"force_update_after_initialpose",
                                                 "laser_model_type", "min_particles",
                                                 "odom_alpha1"}));
}

TEST(NodeParams, RefusesWhatItCannotUse) {
  const struct {
    const char* key;
    ParamValue value;
  } cases[] = {
      {"min_particle", 500},                        // misspelt AMCL name
      {"transform_tolerance", 2.5},                 // beyond AMCL's [0, 2]
      {"transform_tolerance", std::string("0.1")},  // a string
      {"tf_broadcast", 1},                          // an integer for a boolean
      {"initial_cov_xx", 0.0},                      // not positive definite
      {"initial_cov_aa", -0.1},
      {"initial_pose_x", 2e6},
      {"save_pose_rate", 0.0},
      {"save_pose_rate", 11.0},
      {"odom_frame_id", std::string("base_link")},  // two frames the same
      {"base_frame_id", OtherValue{"a list"}},
  };
  for (const auto& c : cases) {
    ParamMap m = minimal();
    m[c.key] = c.value;
    EXPECT_EQ(refusedKey(m), c.key);
  }
  ParamMap no_config = minimal();
  no_config.erase("config");
  EXPECT_EQ(refusedKey(no_config), "config");
  ParamMap no_map = minimal();
  no_map.erase("map_file");
  EXPECT_EQ(refusedKey(no_map), "map_file");
  no_map["use_map_topic"] = true;
  EXPECT_EQ(refusedKey(no_map), "(accepted)");
}

TEST(NodeParams, ErrorTextNamesTheRange) {
  ParamMap m = minimal();
  m["transform_tolerance"] = 5.0;
  try {
    readNodeParams(m);
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "transform_tolerance = 5: expected a value in [0, 2]");
  }
}

}  // namespace
}  // namespace pm::ros1_node
