// The localiser's INI file -> every stage's params struct.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pm/common/params.hpp"
#include "pm/config/config.hpp"
#include "pm/evaluation/reference_compass.hpp"
#include "pm/io/error.hpp"
#include "pm/localize/background_search.hpp"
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

// Every file in configs/ and the loader it is for. A new file fails the test until it
// is listed here with its loader (and a test that loads it).
enum class Loader {
  kLocalize,  // pm-localize: readConfig + evaluation::readReferenceCompass, this test
  kRobot,     // pm-robot: robot::loadRobotConfig, libs/robot/tests/robot_config_test.cpp
  kMslField,  // pm-map-build: mapbuild::loadMslFieldIni, libs/mapbuild/tests/sources_test.cpp,
              // libs/sim_msl/tests/msl_localize_test.cpp (18x12)
};
const std::map<std::string, Loader>& shippedConfigs() {
  static const std::map<std::string, Loader> files = {
      {"mrpt-demo.ini", Loader::kLocalize},       {"radish.ini", Loader::kLocalize},
      {"robvigil.ini", Loader::kLocalize},        {"msl.ini", Loader::kLocalize},
      {"robot-hokuyo.ini", Loader::kRobot},       {"robot-lms100.ini", Loader::kRobot},
      {"robot-msl.ini", Loader::kRobot},          {"robot-replay.ini", Loader::kRobot},
      {"robot-robvigil.ini", Loader::kRobot},     {"msl-field-18x12.ini", Loader::kMslField},
      {"msl-field-lab.ini", Loader::kMslField},   {"msl-field-official.ini", Loader::kMslField},
      {"lidar3d.ini", Loader::kLocalize},
      // pm-robot's half of a live lidar config, loaded after lidar3d.ini's stage sections
      // (RobotVelodyne's config test, libs/robot/tests/robot_velodyne_test.cpp).
      {"robot-velodyne.ini", Loader::kRobot},
  };
  return files;
}

TEST(Config, EveryShippedConfigIsListedWithItsLoaderAndPmLocalizesOnesLoad) {
  std::vector<std::string> on_disk;
  for (const auto& e : std::filesystem::directory_iterator(PM_SOURCE_DIR "/configs")) {
    on_disk.push_back(e.path().filename().string());
  }
  std::sort(on_disk.begin(), on_disk.end());
  std::vector<std::string> listed;
  for (const auto& [name, loader] : shippedConfigs()) listed.push_back(name);
  EXPECT_EQ(on_disk, listed);
  int loaded = 0;
  for (const auto& [name, loader] : shippedConfigs()) {
    if (loader != Loader::kLocalize) continue;
    // As pm-localize reads it: the localiser's sections and the reference compass's.
    EXPECT_NO_THROW({
      io::ConfigReader r(io::IniDocument::load(PM_SOURCE_DIR "/configs/" + name));
      LocalizeConfig c;
      evaluation::ReferenceCompassParams compass;
      readConfig(r, c);
      evaluation::readReferenceCompass(r, compass);
      r.rejectUnknown();
    }) << name;
    EXPECT_NO_THROW(loadLocalizeConfig(PM_SOURCE_DIR "/configs/" + name)) << name;
    ++loaded;
  }
  EXPECT_EQ(loaded, 5);
}

TEST(Config, EachSectionLandsInItsStage) {
  const LocalizeConfig c = fromText(
      "[log]\nmax_time_backwards_s = 2\n[laser]\ndecimation = 3\n"
      "[tracking]\nmin_points = 7\n[odometry]\nsigma_d_per_m = 0.1\n[match]\nlc_m = 1.5\n"
      "[rprop]\nmax_iterations = 40\n[global]\nh_score = 5\n[lost]\ntime_s = 4\n"
      "[odometry_check]\ngap_factor = 5\n");
  EXPECT_DOUBLE_EQ(c.replay.max_time_backwards_s, 2.0);
  EXPECT_EQ(c.laser.decimation, 3);
  EXPECT_EQ(c.localizer.tracking.tracking.min_points, 7);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.odometry.sigma_d_per_m, 0.1);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.match.lc_m, 1.5);
  EXPECT_EQ(c.localizer.tracking.match.rprop.max_iterations, 40);
  EXPECT_EQ(c.localizer.global.h_score, 5);
  EXPECT_DOUBLE_EQ(c.localizer.lost.time_s, 4.0);
  EXPECT_DOUBLE_EQ(c.localizer.tracking.odometry_check.gap_factor, 5.0);
}

// Issue 26: the prior region's four keys are read, and a rectangle with min >= max is an
// error at its line.
TEST(Config, ThePriorRegionIsReadAndChecked) {
  const LocalizeConfig c = fromText(
      "[global]\nprior_x_min_m = -10\nprior_x_max_m = 25.5\nprior_y_min_m = 3\n"
      "prior_y_max_m = 40\n");
  EXPECT_DOUBLE_EQ(c.localizer.global.prior_x_min_m, -10.0);
  EXPECT_DOUBLE_EQ(c.localizer.global.prior_x_max_m, 25.5);
  EXPECT_DOUBLE_EQ(c.localizer.global.prior_y_min_m, 3.0);
  EXPECT_DOUBLE_EQ(c.localizer.global.prior_y_max_m, 40.0);
  EXPECT_FALSE(fromText("").localizer.global.hasPriorRegion());
  const std::string msg = test::thrownMessage<io::ConfigError>([] {
    fromText("[global]\nprior_x_min_m = 5\nprior_x_max_m = 5\nprior_y_max_m = 1\n");
  });
  EXPECT_NE(msg.find("prior_x_max_m"), std::string::npos) << msg;
}

// Issue 27: the window of scans' [global] keys are read, and a count out of range is an
// error naming the key.
TEST(Config, TheWindowOfScansKeysAreReadAndChecked) {
  EXPECT_EQ(fromText("").localizer.global.window_scans, 1);
  const LocalizeConfig c =
      fromText("[global]\nwindow_scans = 10\nwindow_max_age_s = 2.5\nwindow_match = true\n");
  EXPECT_EQ(c.localizer.global.window_scans, 10);
  EXPECT_DOUBLE_EQ(c.localizer.global.window_max_age_s, 2.5);
  EXPECT_TRUE(c.localizer.global.window_match);
  const std::string msg =
      test::thrownMessage<io::ConfigError>([] { fromText("[global]\nwindow_scans = 0\n"); });
  EXPECT_NE(msg.find("window_scans"), std::string::npos) << msg;
}

// Issue 27: the margin held's and the prior margin's [global] keys are read, and a ratio out of range is an error
// naming the key.
TEST(Config, TheMarginHoldAndPriorMarginKeysAreReadAndChecked) {
  EXPECT_DOUBLE_EQ(fromText("").localizer.global.margin_hold_s, 2.0);
  const LocalizeConfig c =
      fromText("[global]\nmargin_hold_s = 0\nmargin_hold_ratio = 0.4\nprior_margin_m = 2.5\n");
  EXPECT_DOUBLE_EQ(c.localizer.global.prior_margin_m, 2.5);
  EXPECT_DOUBLE_EQ(c.localizer.global.margin_hold_s, 0.0);
  EXPECT_DOUBLE_EQ(c.localizer.global.margin_hold_ratio, 0.4);
  const std::string msg =
      test::thrownMessage<io::ConfigError>([] { fromText("[global]\nmargin_hold_ratio = 2\n"); });
  EXPECT_NE(msg.find("margin_hold_ratio"), std::string::npos) << msg;
}

// Issue 27: the background search's [background] keys are read (the angle in degrees), a
// value out of range is an error naming the key, an unknown key one naming the section.
TEST(Config, TheBackgroundSearchSectionIsReadAndChecked) {
  EXPECT_TRUE(fromText("").localizer.background.enabled);
  const LocalizeConfig c = fromText(
      "[background]\nenabled = false\nsuspect_fit = 0.6\ncalm_s = 2\nretry_s = 5\n"
      "fit_gain = 0.25\nmin_fit = 0.8\nmax_ratio = 0.4\nconfirm_scans = 4\n"
      "min_distance_m = 2\nmin_angle_deg = 30\n");
  const localize::BackgroundParams& b = c.localizer.background;
  EXPECT_FALSE(b.enabled);
  EXPECT_DOUBLE_EQ(b.suspect_fit, 0.6);
  EXPECT_DOUBLE_EQ(b.calm_s, 2.0);
  EXPECT_DOUBLE_EQ(b.retry_s, 5.0);
  EXPECT_DOUBLE_EQ(b.fit_gain, 0.25);
  EXPECT_DOUBLE_EQ(b.min_fit, 0.8);
  EXPECT_DOUBLE_EQ(b.max_ratio, 0.4);
  EXPECT_EQ(b.confirm_scans, 4);
  EXPECT_DOUBLE_EQ(b.min_distance_m, 2.0);
  EXPECT_NEAR(b.min_angle_rad, deg2rad(30.0), 1e-12);
  std::string msg = test::thrownMessage<io::ConfigError>(
      [] { fromText("[background]\nconfirm_scans = 0\n"); });
  EXPECT_NE(msg.find("confirm_scans"), std::string::npos) << msg;
  msg = test::thrownMessage<io::ConfigError>([] { fromText("[background]\nfit_gian = 0.3\n"); });
  EXPECT_NE(msg.find("fit_gian"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[background]"), std::string::npos) << msg;
}

// The search's own share of work: absent or 0 leaves [global]'s values to it, a value
// overrides them for the search only, and an override that breaks [global]'s rules (more
// points than its cap) is an error in [background].
TEST(Config, TheBackgroundSearchOverridesTheGlobalWorkForItselfOnly) {
  const LocalizeConfig plain = fromText("[global]\nmin_points_per_hypothesis = 30\n");
  const global::GlobalParams unchanged =
      localize::searchGlobalParams(plain.localizer.global, plain.localizer.background);
  EXPECT_EQ(unchanged.min_points_per_hypothesis, 30);
  EXPECT_EQ(unchanged.max_iterations_per_cycle, 25);
  EXPECT_EQ(unchanged.headings_without_compass, 12);
  const LocalizeConfig c = fromText(
      "[global]\nmin_points_per_hypothesis = 30\n[background]\nmin_points_per_hypothesis = 80\n"
      "max_iterations_per_cycle = 40\nheadings_without_compass = 0\n");
  const global::GlobalParams g =
      localize::searchGlobalParams(c.localizer.global, c.localizer.background);
  EXPECT_EQ(c.localizer.global.min_points_per_hypothesis, 30);  // [global] itself unchanged
  EXPECT_EQ(g.min_points_per_hypothesis, 80);
  EXPECT_EQ(g.max_iterations_per_cycle, 40);
  EXPECT_EQ(g.headings_without_compass, 12);
  std::string msg = test::thrownMessage<io::ConfigError>(
      [] { fromText("[background]\nheadings_without_compass = -1\n"); });
  EXPECT_NE(msg.find("headings_without_compass"), std::string::npos) << msg;
  msg = test::thrownMessage<io::ConfigError>([] {
    fromText(
        "[global]\nmax_points_per_hypothesis = 50\n"
        "[background]\nmin_points_per_hypothesis = 80\n");
  });
  EXPECT_NE(msg.find("[background]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_points_per_hypothesis"), std::string::npos) << msg;
}

// The reference compass is not the localiser's: readConfig leaves [compass] to its own
// loader (evaluation), and loadLocalizeConfig lets it be.
TEST(Config, TheReferenceCompassSectionIsNotTheLocalisersOwn) {
  const std::string msg =
      test::thrownMessage<io::ConfigError>([] { fromText("[compass]\nsigma_deg = 2\n"); });
  EXPECT_NE(msg.find("unknown section [compass]"), std::string::npos) << msg;
  const std::string dir = test::makeTempDir("config");
  test::writeFile(dir + "/c.ini", "[compass]\nsigma_deg = 2\n[lost]\ntime_s = 3\n");
  EXPECT_DOUBLE_EQ(loadLocalizeConfig(dir + "/c.ini").localizer.lost.time_s, 3.0);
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

TEST(Config, TheEffectivePointCountIsReadAndRangeChecked) {
  EXPECT_DOUBLE_EQ(fromText("").localizer.tracking.tracking.match_effective_points, 0.0);
  EXPECT_DOUBLE_EQ(fromText("[tracking]\nmatch_effective_points = 180\n")
                       .localizer.tracking.tracking.match_effective_points,
                   180.0);
  const std::string msg = test::thrownMessage<io::ConfigError>(
      [] { fromText("[tracking]\nmatch_effective_points = 0.5\n"); });
  EXPECT_NE(msg.find("[tracking] match_effective_points"), std::string::npos) << msg;
}

// The checks of a params struct are its own (validate()); the loader only places their
// error at the file's line. One case per struct, and the cross-field ones: the INI
// message carries exactly what the struct says when the same value comes from C++.
struct RangeCase {
  const char* section;
  const char* key;
  const char* text;  // the value in the file
  std::function<void(LocalizeConfig&)> set;  // the same value from C++
};

// What the params of a whole config throw when checked from C++.
ParamError validationError(const LocalizeConfig& c) {
  try {
    inSection("log", [&] { c.replay.validate(); });
    inSection("laser", [&] { c.laser.validate(); });
    if (c.tilting) inSection("tilting_laser", [&] { c.tilting->validate(); });
    if (c.lidar) inSection("lidar3d", [&] { c.lidar->validate(); });
    c.localizer.validate();
  } catch (const ParamError& e) {
    return e;
  }
  return ParamError("", "");
}

TEST(Config, EachStructsRangeReachesTheFileWithItsLine) {
  const std::vector<RangeCase> cases = {
      {"log", "carmen_range_max_m", "0.01", [](auto& c) { c.replay.carmen_range_max_m = 0.01; }},
      {"laser", "decimation", "0", [](auto& c) { c.laser.decimation = 0; }},
      {"tilting_laser", "tilt_max_deg", "95",
       [](auto& c) { c.tilting.emplace().tilt_max_rad = deg2rad(95.0); }},
      {"lidar3d", "voxel_m", "11", [](auto& c) { c.lidar.emplace().voxel_m = 11.0; }},
      {"lidar3d", "max_points", "0", [](auto& c) { c.lidar.emplace().max_points = 0; }},
      {"lidar3d", "sweep_period_s", "2", [](auto& c) { c.lidar.emplace().sweep_period_s = 2.0; }},
      {"lidar3d", "stamp_at_fraction", "-1",
       [](auto& c) { c.lidar.emplace().stamp_at_fraction = -1.0; }},
      {"lidar3d", "range_min_m", "-1", [](auto& c) { c.lidar.emplace().range_min_m = -1.0; }},
      {"tracking", "min_points", "0",
       [](auto& c) { c.localizer.tracking.tracking.min_points = 0; }},
      {"odometry", "sigma_d_per_m", "11",
       [](auto& c) { c.localizer.tracking.odometry.sigma_d_per_m = 11.0; }},
      {"odometry_check", "min_step_dt_s", "0",
       [](auto& c) { c.localizer.tracking.odometry_check.min_step_dt_s = 0.0; }},
      {"match", "variance_min_xy_m2", "2",
       [](auto& c) { c.localizer.tracking.match.variance_min_xy_m2 = 2.0; }},
      {"rprop", "eta_plus", "0.5",
       [](auto& c) { c.localizer.tracking.match.rprop.eta_plus = 0.5; }},
      {"global", "polish_radius_m", "100",
       [](auto& c) { c.localizer.global.polish_radius_m = 100; }},
      {"lost", "time_s", "-1", [](auto& c) { c.localizer.lost.time_s = -1.0; }},
      // Cross-field: the key that breaks the condition is in the file ...
      {"global", "max_points_per_hypothesis", "12",
       [](auto& c) { c.localizer.global.max_points_per_hypothesis = 12; }},
      {"rprop", "step_init_xy_m", "0.000005",  // below step_min_xy_m = 1e-5
       [](auto& c) { c.localizer.tracking.match.rprop.step_init_xy_m = 0.000005; }},
  };
  for (const RangeCase& rc : cases) {
    LocalizeConfig c;
    rc.set(c);
    const ParamError e = validationError(c);
    ASSERT_EQ(e.section(), rc.section) << rc.key;
    ASSERT_EQ(e.key(), rc.key);
    const std::string text =
        std::string("[") + rc.section + "]\n" + rc.key + " = " + rc.text + "\n";
    EXPECT_EQ(test::thrownMessage<io::ConfigError>([&] { fromText(text); }),
              std::string("test.ini:2: [") + rc.section + "] " + rc.key + " = '" + rc.text +
                  "': expected " + e.expected())
        << text;
  }
  // ... or not (a default that another key made invalid): the section's line.
  EXPECT_EQ(test::thrownMessage<io::ConfigError>(
                [] { fromText("[rprop]\nstep_init_xy_m = 0.5\n"); }),
            "test.ini:1: [rprop] step_max_xy_m: expected a value >= step_init_xy_m");
}

// A section a file does not have keeps its defaults, and they pass their own checks.
TEST(Config, TheDefaultsPassTheirOwnChecks) {
  EXPECT_EQ(validationError(fromText("")).key(), "");
  LocalizeConfig with_tilting;
  with_tilting.tilting.emplace();
  EXPECT_EQ(validationError(with_tilting).key(), "");
  LocalizeConfig with_lidar;
  with_lidar.lidar.emplace();
  EXPECT_EQ(validationError(with_lidar).key(), "");
}

// [lidar3d]: every key lands in its field; with [tilting_laser] too it is an error.
TEST(Config, TheLidarSectionLandsInItsStageAndExcludesTheTiltingLaser) {
  const LocalizeConfig c = fromText(
      "[log]\nlidar_label = VLP\n[lidar3d]\nz_min_m = 2\nz_max_m = 3\nrange_min_m = 0.5\n"
      "range_max_m = 50\nvoxel_m = 0.2\nmax_points = 900\ndeskew = false\n"
      "sweep_period_s = 0.05\nstamp_at_fraction = 0\n");
  ASSERT_TRUE(c.lidar);
  EXPECT_EQ(c.replay.lidar_label, "VLP");
  EXPECT_DOUBLE_EQ(c.lidar->z_min_m, 2.0);
  EXPECT_DOUBLE_EQ(c.lidar->z_max_m, 3.0);
  EXPECT_DOUBLE_EQ(c.lidar->range_min_m, 0.5);
  EXPECT_DOUBLE_EQ(c.lidar->range_max_m, 50.0);
  EXPECT_DOUBLE_EQ(c.lidar->voxel_m, 0.2);
  EXPECT_EQ(c.lidar->max_points, 900);
  EXPECT_FALSE(c.lidar->deskew);
  EXPECT_DOUBLE_EQ(c.lidar->sweep_period_s, 0.05);
  EXPECT_DOUBLE_EQ(c.lidar->stamp_at_fraction, 0.0);
  const std::string msg = test::thrownMessage<io::ConfigError>(
      [] { fromText("[tilting_laser]\nz_min_m = 1.8\n[lidar3d]\nz_min_m = 1.8\n"); });
  EXPECT_EQ(msg, "test.ini:3: [lidar3d] and [tilting_laser] both choose the sensor stage; keep one");
  // a cross-field check: z_max below z_min
  EXPECT_NE(test::thrownMessage<io::ConfigError>([] { fromText("[lidar3d]\nz_max_m = 1\n"); })
                .find("[lidar3d] z_max_m"),
            std::string::npos);
}

}  // namespace
}  // namespace pm::config
