// The localiser's INI file -> every stage's params struct.
#include <gtest/gtest.h>

#include <string>

#include "pm/config/config.hpp"
#include "pm/io/error.hpp"
#include "pm_test_util.hpp"

namespace pm::config {
namespace {

LocalizeConfig fromText(const std::string& text) {
  LocalizeConfig c;
  io::ConfigReader r(io::IniDocument::parse(text, "test.ini"));
  readConfig(r, c);
  r.rejectUnknown();
  return c;
}

TEST(Config, TheShippedConfigsLoad) {
  for (const char* name : {"radish.ini", "mrpt-demo.ini"}) {
    EXPECT_NO_THROW(loadLocalizeConfig(std::string(PM_SOURCE_DIR) + "/configs/" + name)) << name;
  }
}

TEST(Config, EachSectionLandsInItsStage) {
  const LocalizeConfig c = fromText(
      "[log]\nmax_time_backwards_s = 2\n[laser]\ndecimation = 3\n"
      "[tracking]\nmin_points = 7\n[odometry]\nsigma_d_per_m = 0.1\n[match]\nlc_m = 1.5\n"
      "[rprop]\nmax_iterations = 40\n[global]\nh_score = 5\n[lost]\ntime_s = 4\n"
      "[compass]\nsigma_deg = 2\n");
  EXPECT_DOUBLE_EQ(c.replay.max_time_backwards_s, 2.0);
  EXPECT_EQ(c.laser.decimation, 3);
  EXPECT_EQ(c.localizer.tracking.tracking.min_points, 7);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.odometry.sigma_d_per_m, 0.1);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.match.lc_m, 1.5);
  EXPECT_EQ(c.localizer.tracking.match.rprop.max_iterations, 40);
  EXPECT_EQ(c.localizer.global.h_score, 5);
  EXPECT_DOUBLE_EQ(c.localizer.lost.time_s, 4.0);
  EXPECT_DOUBLE_EQ(c.compass.sigma_rad, deg2rad(2.0));
}

TEST(Config, TheTrackersOwnLcIsReadAndRangeChecked) {
  EXPECT_DOUBLE_EQ(fromText("").localizer.tracking.tracking.match_lc_m, 0.0);
  const LocalizeConfig c = fromText("[tracking]\nmatch_lc_m = 0.1\n[match]\nlc_m = 1.0\n");
  EXPECT_DOUBLE_EQ(c.localizer.tracking.tracking.match_lc_m, 0.1);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.match.lc_m, 1.0);  // global localisation's stays
  const std::string msg = test::thrownMessage<io::ConfigError>(
      [] { fromText("[tracking]\nmatch_lc_m = -0.1\n"); });
  EXPECT_NE(msg.find("[tracking] match_lc_m"), std::string::npos) << msg;
}

TEST(Config, CompassBurstsAndTheirMistakes) {
  const LocalizeConfig c = fromText("[compass]\nbursts = 10:5:60, 40 : 2 : -30\n");
  ASSERT_EQ(c.compass.bursts.size(), 2u);
  EXPECT_DOUBLE_EQ(c.compass.bursts[1].start_s, 40.0);
  EXPECT_DOUBLE_EQ(c.compass.bursts[1].duration_s, 2.0);
  EXPECT_DOUBLE_EQ(c.compass.bursts[1].offset_rad, deg2rad(-30.0));
  for (const char* bad : {"10:5", "10:5:60:1", "10:-5:60", "10:x:60", "10:5:nan"}) {
    const std::string msg = test::thrownMessage<io::ConfigError>(
        [&] { fromText(std::string("[compass]\n\nbursts = ") + bad + "\n"); });
    EXPECT_EQ(msg.rfind("test.ini:3: [compass] bursts:", 0), 0u) << bad << ": " << msg;
  }
}

}  // namespace
}  // namespace pm::config
