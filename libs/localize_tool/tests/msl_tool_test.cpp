// pm-localize on MSL camera logs: a simulated run (pm-simulate msl) replayed with
// configs/msl.ini, tracking and global localisation against the simulator's truth, the
// field-symmetry report without a compass, and the camera's bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "pm/io/ini.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/sim_msl/tool.hpp"
#include "pm_test_util.hpp"

namespace {

const std::string kConfig = std::string(PM_SOURCE_DIR) + "/configs/msl.ini";
const std::string kField = std::string(PM_SOURCE_DIR) + "/configs/msl-field-18x12.ini";

struct SimRun {
  std::string dir, map, log, truth;
};

// One simulated run and the field map, made once per (seconds, seed, rate).
SimRun simulate(const std::string& tag, const std::string& seconds, const std::string& seed, const std::string& rate) {
  SimRun r;
  r.dir = std::filesystem::path(pm::test::makeTempDir(tag)).lexically_normal().string();
  const auto sim = pm::test::runTool(pm::sim_msl::runSimulateMslTool, "msl",
                                     {"--field", kField, "--out", r.dir, "--seconds", seconds, "--seed", seed,
                                      "--rate", rate, "--quiet"});
  EXPECT_EQ(sim.code, 0) << sim.err;
  r.map = r.dir + "/field.pmmap";
  const auto mb = pm::test::runTool(pm::mapbuild::runMapBuildTool, "pm-map-build",
                                    {kField, "--out", r.map, "--quiet"});
  EXPECT_EQ(mb.code, 0) << mb.err;
  r.log = r.dir + "/log.rawlog";
  r.truth = r.dir + "/truth.tum";
  return r;
}

std::string initOf(const SimRun& r) {
  const auto t = pm::io::readTum(r.truth);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f", t[0].pose.x, t[0].pose.y, t[0].pose.theta * 180 / M_PI);
  return buf;
}

double iniValue(const std::string& file, const std::string& section, const std::string& key) {
  const auto doc = pm::io::IniDocument::load(file);
  const auto* e = doc.find(section, key);
  EXPECT_NE(e, nullptr) << section << "." << key;
  return e ? std::stod(e->value) : NAN;
}

}  // namespace

TEST(LocalizeMsl, TracksASimulatedCameraLogWithinThePaperTargets) {
  const SimRun r = simulate("msltrack", "3", "9", "25");
  const auto run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize",
                                     {"--map", r.map, "--log", r.log, "--config", kConfig, "--init", initOf(r),
                                      "--out", r.dir + "/est.tum", "--reference", r.truth, "--summary",
                                      r.dir + "/sum.ini", "--quiet"});
  ASSERT_EQ(run.code, 0) << run.err;
  std::printf("%s", run.out.c_str());
  EXPECT_EQ(iniValue(r.dir + "/sum.ini", "accuracy", "matched"), 76);
  EXPECT_LE(iniValue(r.dir + "/sum.ini", "accuracy", "position_mean_m"), 0.03);
  EXPECT_LE(iniValue(r.dir + "/sum.ini", "accuracy", "heading_mean_deg"), 0.5);
}

TEST(LocalizeMsl, GlobalWithTheLogsCompassAndTheSymmetryReportWithout) {
  const SimRun r = simulate("mslglobal", "8", "5", "10");
  auto run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize",
                               {"--map", r.map, "--log", r.log, "--config", kConfig, "--global", "--out",
                                r.dir + "/g.tum", "--reference", r.truth, "--summary", r.dir + "/g.ini", "--quiet"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("global localisation: decided"), std::string::npos) << run.out;
  EXPECT_LE(iniValue(r.dir + "/g.ini", "accuracy", "position_max_m"), 0.1);
  EXPECT_EQ(run.err.find("field symmetry"), std::string::npos) << run.err;

  // No compass: the halves cannot be told apart, and the tool says so, whether the
  // global localiser decided (noise made one twin's cost half the other's) or not.
  for (const std::string seconds : {"8", "4"}) {
    const std::string log = seconds == "8" ? r.log : simulate("mslglobal4", seconds, "5", "10").log;
    run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize",
                            {"--map", r.map, "--log", log, "--config", kConfig, "--global", "--compass", "none",
                             "--out", r.dir + "/n.tum", "--quiet"});
    ASSERT_EQ(run.code, 0) << run.err;
    const bool decided = run.out.find("global localisation: decided") != std::string::npos;
    EXPECT_NE(run.err.find(decided ? "warning: field symmetry: the pose chosen without a compass fits as well "
                                     "turned by 180 degrees"
                                   : "warning: field symmetry: no decision without a compass"),
              std::string::npos)
        << seconds << " s, decided " << decided << ": " << run.err << run.out;
  }
}

// Issue 27: the robot's own half as [global]'s prior region (a robot is put on the field
// in its own half) tells the twins apart without a compass: the decision is the truth, and
// the tool reports no symmetry (the run starts 3 m or more from the halfway line).
TEST(LocalizeMsl, WithoutACompassTheOwnHalfAsPriorRegionTellsTheHalf) {
  const SimRun r = simulate("mslhalf", "8", "5", "10");
  const auto start = pm::io::readTum(r.truth).front().pose;
  ASSERT_GT(std::abs(start.x), 3.0) << "seed 5 no longer starts clear of the halfway line";
  std::string ini = pm::test::readFile(kConfig);
  const std::size_t at = ini.find("[global]");
  ASSERT_NE(at, std::string::npos);
  const std::string half = start.x < 0 ? "prior_x_min_m = -100\nprior_x_max_m = 0\n"
                                       : "prior_x_min_m = 0\nprior_x_max_m = 100\n";
  ini.insert(ini.find('\n', at) + 1, half + "prior_y_min_m = -100\nprior_y_max_m = 100\n");
  pm::test::writeFile(r.dir + "/half.ini", ini);
  const auto run = pm::test::runTool(
      pm::localize_tool::runLocalizeTool, "pm-localize",
      {"--map", r.map, "--log", r.log, "--config", r.dir + "/half.ini", "--global", "--compass",
       "none", "--out", r.dir + "/h.tum", "--reference", r.truth, "--summary", r.dir + "/h.ini",
       "--quiet"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("global localisation: decided"), std::string::npos) << run.out;
  EXPECT_LE(iniValue(r.dir + "/h.ini", "accuracy", "position_max_m"), 0.1);
  EXPECT_EQ(run.err.find("field symmetry"), std::string::npos) << run.err;
}

TEST(LocalizeMsl, BadCameraInput) {
  const SimRun r = simulate("mslbad", "0.2", "2", "25");
  const std::vector<std::string> base = {"--map", r.map, "--log", r.log, "--config", kConfig, "--init",
                                         initOf(r), "--out", r.dir + "/o.tum", "--quiet"};
  // A truncated colour table.
  pm::test::writeFile(r.dir + "/short.lut", "PMCOLLUT");
  auto args = base;
  args.insert(args.end(), {"--lut", r.dir + "/short.lut"});
  auto run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize", args);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("short.lut:byte 8: truncated colour LUT"), std::string::npos) << run.err;
  EXPECT_FALSE(pm::test::fileExists(r.dir + "/o.tum"));

  // An image of another size than the first: named with its rawlog entry.
  cv::imwrite(r.dir + "/log_Images/img_000003.png", cv::Mat(100, 120, CV_8UC3, cv::Scalar(0, 120, 0)));
  run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize", base);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("log.rawlog:entry 11: scan lines: expected a continuous 8-bit BGR image (CV_8UC3) of "
                         "656x494, got CV_8UC3 120x100"),
            std::string::npos)
      << run.err;
  // A missing image file.
  std::filesystem::remove(r.dir + "/log_Images/img_000003.png");
  run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize", base);
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("img_000003.png is missing or not an image"), std::string::npos) << run.err;
  EXPECT_FALSE(pm::test::fileExists(r.dir + "/o.tum"));

  // A camera config for a laser log, and [scan] without [mirror].
  pm::test::writeFile(r.dir + "/bad.ini", "[scan]\nscan_lines = 90\n");
  run = pm::test::runTool(pm::localize_tool::runLocalizeTool, "pm-localize",
                          {"--map", r.map, "--log", r.log, "--config", r.dir + "/bad.ini", "--init", initOf(r),
                           "--out", r.dir + "/o.tum"});
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(run.err.find("[scan] without a [mirror] section"), std::string::npos) << run.err;
}
