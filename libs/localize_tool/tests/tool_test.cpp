// pm-localize end to end through runLocalizeTool on a synthetic run with ground truth:
// the outputs, the options, and each bad input of issue 4 (clear message, non-zero exit,
// outputs that are either absent or complete up to where the log broke off).
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/serialization/CArchive.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pm/io/ini.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm_test_util.hpp"
#include "scenario.hpp"

namespace pm::localize_test {
namespace {

using test::fileExists;
using test::listDir;
using test::makeTempDir;
using test::readFile;
using test::writeFile;

using test::ToolRun;

ToolRun run(std::vector<std::string> args) {
  return test::runTool(localize_tool::runLocalizeTool, "pm-localize", std::move(args));
}

bool has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

using test::CsvTable;
using test::readCsv;

class LocalizeTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = makeTempDir("localize");
    scenario_ = makeScenario();
    writeMap(scenario_, path("map.pmmap"));
    writeFile(path("run.clf"), carmenLog(scenario_));
    writeFile(path("truth.tum"), truthTum(scenario_));
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string init() const {
    const Pose2D& p = scenario_.truth.front();
    std::ostringstream s;
    s << p.x << "," << p.y << "," << rad2deg(p.theta);
    return s.str();
  }
  std::vector<std::string> base(const std::string& log) const {
    return {"--map", path("map.pmmap"), "--log", log, "--out", path("traj.tum"), "--steps",
            path("steps.csv"), "--init", init(), "--quiet"};
  }
  // Largest position error of the written trajectory against the truth, by ipc time.
  double maxErrorAgainstTruth(std::size_t first_scan = 0) const {
    const std::vector<io::TumPose> est = io::readTum(path("traj.tum"));
    EXPECT_EQ(est.size(), scenario_.truth.size() - first_scan);
    double worst = 0.0;
    for (std::size_t i = 0; i < est.size(); ++i) {
      const std::size_t k = i + first_scan;
      EXPECT_NEAR(est[i].t, scenario_.t_ipc[k], 1e-6) << "TUM t must be the ipc time";
      worst = std::max(worst, std::hypot(est[i].pose.x - scenario_.truth[k].x,
                                         est[i].pose.y - scenario_.truth[k].y));
    }
    return worst;
  }
  void writeConfig(const std::string& name, const std::string& text) const {
    writeFile(path(name), text);
  }

  std::string dir_;
  Scenario scenario_;
};

TEST_F(LocalizeTool, TracksTheSyntheticRunWithin3cmDespiteOdometryDrift) {
  const ToolRun r = run(base(path("run.clf")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(maxErrorAgainstTruth(), 0.03);
  const CsvTable rows = readCsv(path("steps.csv"));
  ASSERT_EQ(rows.size(), scenario_.truth.size());
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows.at(k, "state"), "TRACKING") << k;
  // Both clocks of a CARMEN log are in the steps file.
  EXPECT_NEAR(std::stod(rows.at(3, "t")), scenario_.t_ipc[3], 1e-6);
  EXPECT_NEAR(std::stod(rows.at(3, "t_logger")), scenario_.t_logger[3], 1e-6);
}

TEST_F(LocalizeTool, ReferenceAndSummaryReportTheErrorAgainstTheTruth) {
  auto args = base(path("run.clf"));
  for (const char* a : {"--reference", "", "--summary", ""}) args.push_back(a);
  args[args.size() - 3] = path("truth.tum");
  args[args.size() - 1] = path("summary.ini");
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "position error [m]")) << r.out;
  const io::IniDocument doc = io::IniDocument::load(path("summary.ini"));
  ASSERT_TRUE(doc.hasKey("accuracy", "position_max_m"));
  const double reported = std::stod(doc.find("accuracy", "position_max_m")->value);
  EXPECT_NEAR(reported, maxErrorAgainstTruth(), 1e-6);
  EXPECT_EQ(doc.find("accuracy", "matched")->value, std::to_string(scenario_.truth.size()));
  EXPECT_EQ(doc.find("run", "log_complete")->value, "true");
}

TEST_F(LocalizeTool, ReportWritesTheErrorPlotsAndTheTrajectoryPicture) {
  auto args = base(path("run.clf"));
  for (const std::string& a : {std::string("--reference"), path("truth.tum"),
                               std::string("--report"), path("report/sub")}) {
    args.push_back(a);
  }
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> names = listDir(path("report/sub"));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"heading_error.png", "position_error.png",
                                             "trajectory.png"}));
  for (const std::string& n : names) {
    const std::string png = readFile(path("report/sub/" + n));
    EXPECT_EQ(png.substr(1, 3), "PNG") << n;
    EXPECT_TRUE(has(r.out, "plot: " + path("report/sub/" + n))) << r.out;
  }
}

TEST_F(LocalizeTool, ReportWithoutReferenceDrawsOnlyTheTrajectory) {
  auto args = base(path("run.clf"));
  args.push_back("--report");
  args.push_back(path("rep"));
  ASSERT_EQ(run(args).code, 0);
  EXPECT_EQ(listDir(path("rep")), std::vector<std::string>{"trajectory.png"});
}

// A relations file with the true motions between scans 5 apart: the tool's relative
// error must equal the one computed here from its own trajectory output.
TEST_F(LocalizeTool, RelationsFileIsScoredOnTheTumTimes) {
  std::string rel = "# t1 t2 x y z roll pitch yaw\n";
  for (std::size_t k = 0; k + 5 < scenario_.truth.size(); k += 5) {
    const Pose2D d = between(scenario_.truth[k], scenario_.truth[k + 5]);
    std::ostringstream l;
    l.precision(12);
    l << scenario_.t_ipc[k] << " " << scenario_.t_ipc[k + 5] << " " << d.x << " " << d.y
      << " 0 0 0 " << d.theta << "\n";
    rel += l.str();
  }
  writeFile(path("run.relations"), rel);
  auto args = base(path("run.clf"));
  for (const std::string& a : {std::string("--relations"), path("run.relations"),
                               std::string("--summary"), path("s.ini")}) {
    args.push_back(a);
  }
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<io::TumPose> est = io::readTum(path("traj.tum"));
  ASSERT_EQ(est.size(), scenario_.truth.size());
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k + 5 < scenario_.truth.size(); k += 5, ++n) {
    const Pose2D e = between(between(scenario_.truth[k], scenario_.truth[k + 5]),
                             between(est[k].pose, est[k + 5].pose));
    sum += std::hypot(e.x, e.y);
  }
  const io::IniDocument doc = io::IniDocument::load(path("s.ini"));
  ASSERT_TRUE(doc.hasSection("relations_file")) << readFile(path("s.ini"));
  EXPECT_EQ(doc.find("relations_file", "matched")->value, std::to_string(n));
  EXPECT_NEAR(std::stod(doc.find("relations_file", "translation_mean_m")->value), sum / n, 1e-6);
  EXPECT_TRUE(has(r.out, "relative error vs " + path("run.relations"))) << r.out;
}

TEST_F(LocalizeTool, StartScanSkipsTheScansBeforeIt) {
  const Pose2D& p = scenario_.truth[20];
  auto args = base(path("run.clf"));
  args[9] = std::to_string(p.x) + "," + std::to_string(p.y) + "," +
            std::to_string(rad2deg(p.theta));
  args.push_back("--start-scan");
  args.push_back("20");
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(maxErrorAgainstTruth(20), 0.03);
  EXPECT_TRUE(has(r.out, "from scan 20")) << r.out;
}

TEST_F(LocalizeTool, TruncatedLogStopsSayingWhereAndKeepsCompleteOutputs) {
  const std::string text = carmenLog(scenario_);
  // Cut inside the 31st FLASER line: 30 complete scans survive (line 1 is a comment).
  std::size_t pos = 0;
  for (int i = 0; i < 31; ++i) pos = text.find('\n', pos) + 1;
  writeFile(path("cut.clf"), text.substr(0, pos + 40));
  const ToolRun r = run(base(path("cut.clf")));
  EXPECT_EQ(r.code, localize_tool::kExitPartial) << "a partial run has its own exit code";
  EXPECT_TRUE(has(r.err, "partial")) << r.err;
  EXPECT_TRUE(has(r.err, "cut.clf")) << r.err;
  EXPECT_TRUE(has(r.err, "cut.clf:32")) << r.err;
  EXPECT_TRUE(has(r.err, "30 steps")) << r.err;
  // Whatever was written is whole: every TUM line parses and the CSV has 30 rows.
  EXPECT_EQ(io::readTum(path("traj.tum")).size(), 30u);
  EXPECT_EQ(readCsv(path("steps.csv")).size(), 30u);
}

TEST_F(LocalizeTool, ScansWithNoValidRangeArePredictionOnlyAndSaySo) {
  std::string text = "# scans 10..14 hold nothing usable\n";
  const std::vector<std::string> zeros(180, "0");
  for (std::size_t k = 0; k < scenario_.truth.size(); ++k) {
    if (k >= 10 && k < 15) {
      text += flaserLine(scenario_, k, &zeros);
    } else {
      text += flaserLine(scenario_, k);
    }
  }
  writeFile(path("blind.clf"), text);
  const ToolRun r = run(base(path("blind.clf")));
  ASSERT_EQ(r.code, 0) << r.err;
  const CsvTable rows = readCsv(path("steps.csv"));
  ASSERT_EQ(rows.size(), scenario_.truth.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const bool blind = k >= 10 && k < 15;
    EXPECT_EQ(rows.at(k, "state"), blind ? "PREDICT_ONLY" : "TRACKING") << k;
    if (blind) {
      EXPECT_EQ(rows.at(k, "points"), "0") << "no point may come from an invalid range";
      EXPECT_FALSE(rows.at(k, "note").empty()) << "the note says why";
    }
  }
  EXPECT_TRUE(has(r.out, "5 prediction-only")) << r.out;
  EXPECT_LT(maxErrorAgainstTruth(), 0.05);
}

// A CARMEN log is text written by a logger: "nan" where a range belongs is corruption,
// not a reading, so the replay stops there with file, line and field named.
TEST_F(LocalizeTool, NanRangeInACarmenLineStopsTheRunNamingTheField) {
  std::string text;
  for (std::size_t k = 0; k < scenario_.truth.size(); ++k) {
    std::vector<std::string> r;
    for (std::size_t i = 0; i < scenario_.ranges[k].size(); ++i) {
      const double v = scenario_.ranges[k][i];
      std::ostringstream s;
      s.precision(9);
      s << (k == 25 && i == 7 ? std::nan("") : std::isfinite(v) ? v : 81.9);
      r.push_back(s.str());
    }
    text += flaserLine(scenario_, k, &r);
  }
  writeFile(path("nan.clf"), text);
  const ToolRun r = run(base(path("nan.clf")));
  EXPECT_EQ(r.code, localize_tool::kExitPartial);  // the log breaks off at the bad line
  EXPECT_TRUE(has(r.err, "nan.clf:26")) << r.err;
  EXPECT_TRUE(has(r.err, "expected a finite number")) << r.err;
  EXPECT_EQ(io::readTum(path("traj.tum")).size(), 25u);
}

TEST_F(LocalizeTool, ReferenceThatPairsWithNoStepIsAnErrorSayingWhy) {
  // The truth, 1000 s later: no estimate within the pairing tolerance, and a TUM file
  // has no scans to pair by content.
  std::string text;
  for (const io::TumPose& p : io::readTum(path("truth.tum"))) {
    std::ostringstream line;
    line.precision(15);
    line << p.t + 1000.0 << " " << p.pose.x << " " << p.pose.y << " 0 0 0 "
         << std::sin(p.pose.theta / 2) << " " << std::cos(p.pose.theta / 2) << "\n";
    text += line.str();
  }
  writeFile(path("late.tum"), text);
  auto args = base(path("run.clf"));
  args.push_back("--reference");
  args.push_back(path("late.tum"));
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, localize_tool::kExitBadInput);
  EXPECT_TRUE(has(r.err, "late.tum")) << r.err;
  EXPECT_TRUE(has(r.err, "no reference pose could be paired")) << r.err;
  EXPECT_TRUE(has(r.err, "span t =")) << r.err;
}

TEST_F(LocalizeTool, ReferenceWithUnusableTimesIsPairedByScanContent) {
  // The log itself as a CARMEN reference, its clock shifted by 1000 s: only the ranges
  // can pair its keyframes with the steps, and every one of them must pair.
  Scenario s = scenario_;
  for (double& t : s.t_logger) t += 1000.0;
  for (double& t : s.t_ipc) t += 1000.0;
  writeFile(path("shifted.clf"), carmenLog(s));
  auto args = base(path("run.clf"));
  args.push_back("--reference");
  args.push_back(path("shifted.clf"));
  args.push_back("--summary");
  args.push_back(path("summary.ini"));
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::IniDocument sum = io::IniDocument::load(path("summary.ini"));
  ASSERT_NE(sum.find("accuracy", "matched"), nullptr);
  EXPECT_EQ(std::stoul(sum.find("accuracy", "matched")->value), scenario_.truth.size());
  EXPECT_EQ(sum.find("accuracy", "unmatched")->value, "0");
}

TEST_F(LocalizeTool, TimestampJumpingBackIsAnErrorNamingTheLine) {
  Scenario s = scenario_;
  for (std::size_t k = 20; k < s.t_logger.size(); ++k) s.t_logger[k] -= 5.0;
  writeFile(path("back.clf"), carmenLog(s));
  const ToolRun r = run(base(path("back.clf")));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "back.clf")) << r.err;
  EXPECT_TRUE(has(r.err, "line 22")) << r.err;
  EXPECT_TRUE(has(r.err, "backwards")) << r.err;
  EXPECT_FALSE(fileExists(path("traj.tum"))) << "no output from a rejected log";
}

TEST_F(LocalizeTool, SmallTimestampJitterIsKeptInFileOrder) {
  Scenario s = scenario_;
  // Stamped before the line above it, as in the Intel log: the lines are 0.2 s apart, so
  // 0.5 s back is 0.3 s before the line above.
  s.t_logger[20] -= 0.5;
  writeFile(path("jitter.clf"), carmenLog(s));
  const ToolRun r = run(base(path("jitter.clf")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "1 scan is stamped up to 0.30 s earlier than a line above them (the log's "
                         "clock jitter, within max_time_backwards_s = 1 s); they are replayed in "
                         "file order"))
      << r.out;
  EXPECT_LT(maxErrorAgainstTruth(), 0.03);
}

TEST_F(LocalizeTool, InitialPoseOutsideTheMapIsRejected) {
  auto args = base(path("run.clf"));
  args[9] = "500,0,0";
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "outside the map")) << r.err;
  EXPECT_TRUE(has(r.err, "map.pmmap")) << r.err;
}

TEST_F(LocalizeTool, ConfigThatDisagreesWithTheMapIsRejected) {
  writeConfig("wide.ini", "[match]\nlc_m = 3.0\n");  // the map's field stops at 2 m
  auto args = base(path("run.clf"));
  args.push_back("--config");
  args.push_back(path("wide.ini"));
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "wide.ini")) << r.err;
  EXPECT_TRUE(has(r.err, "lc_m")) << r.err;
  EXPECT_TRUE(has(r.err, "d_max")) << r.err;
}

TEST_F(LocalizeTool, UnknownConfigKeyNamesFileSectionAndKey) {
  writeConfig("typo.ini", "[tracking]\nmin_point = 10\n");
  auto args = base(path("run.clf"));
  args.push_back("--config");
  args.push_back(path("typo.ini"));
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "typo.ini:2")) << r.err;
  EXPECT_TRUE(has(r.err, "[tracking]")) << r.err;
  EXPECT_TRUE(has(r.err, "min_point")) << r.err;
}

TEST_F(LocalizeTool, ConfigValuesOutOfRangeNameTheKeyAndTheRange) {
  struct Case {
    const char* text;
    const char* expected;
  };
  for (const Case c : {Case{"[rprop]\neta_plus = 0.5\n", "[rprop] eta_plus = '0.5': expected a value in [1.0001, 10]"},
                       Case{"[global]\npolish_radius_m = 100\n", "[global] polish_radius_m = '100': expected a value in [0, 5]"},
                       Case{"[match]\nlc_m = -1\n", "[match] lc_m = '-1': expected a value in [0.01, 100]"},
                       Case{"[tracking]\nmin_points = 0\n", "[tracking] min_points = '0': expected an integer in [1, 1000000]"},
                       Case{"[odometry_check]\nmax_turn_rate_per_s_deg = 0\n",
                            "max_turn_rate_per_s_deg = '0': expected a value in [1, 7200] degrees"}}) {
    writeConfig("range.ini", c.text);
    auto args = base(path("run.clf"));
    args.push_back("--config");
    args.push_back(path("range.ini"));
    const ToolRun r = run(args);
    EXPECT_EQ(r.code, localize_tool::kExitBadInput) << c.text;
    EXPECT_TRUE(has(r.err, "range.ini:2")) << r.err;
    EXPECT_TRUE(has(r.err, c.expected)) << r.err;
  }
}

TEST_F(LocalizeTool, StartScanOutOfRangeIsAnError) {
  auto huge = base(path("run.clf"));
  huge.push_back("--start-scan");
  huge.push_back("1e30");
  const ToolRun h = run(huge);
  EXPECT_EQ(h.code, localize_tool::kExitUsage);
  EXPECT_TRUE(has(h.err, "--start-scan takes a scan index in [0, 1e12]")) << h.err;
  auto past = base(path("run.clf"));
  past.push_back("--start-scan");
  past.push_back("100000");
  const ToolRun p = run(past);
  EXPECT_EQ(p.code, localize_tool::kExitBadInput);
  EXPECT_TRUE(has(p.err, "--start-scan 100000 is past the end of the log")) << p.err;
  EXPECT_FALSE(fileExists(path("traj.tum")));
}

TEST_F(LocalizeTool, CorruptMapIsRejected) {
  std::string bytes = readFile(path("map.pmmap"));
  bytes[bytes.size() / 2] ^= 0x5a;
  writeFile(path("bad.pmmap"), bytes);
  auto args = base(path("run.clf"));
  args[1] = path("bad.pmmap");
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "bad.pmmap")) << r.err;
}

TEST_F(LocalizeTool, BadCommandLinesExitWith2AndUsage) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--log", "x.clf", "--out", "t.tum"},
        std::vector<std::string>{"--map", "m", "--log", "l.clf", "--out", "t", "--init", "1,2"},
        std::vector<std::string>{"--map", "m", "--log", "l.clf", "--out", "t", "--frobnicate"}}) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(has(r.err, "usage:")) << r.err;
  }
}

// --global: no pose until a hypothesis is chosen, then tracking from it (issue 5).
TEST_F(LocalizeTool, GlobalWritesNoPoseWhileInitialisingThenTracksTheTruth) {
  auto args = base(path("run.clf"));
  args.erase(args.begin() + 8, args.begin() + 10);  // no --init
  for (const std::string& a :
       {std::string("--global"), std::string("--hypotheses"), path("hyp.csv"),
        std::string("--summary"), path("s.ini"), std::string("--report"), path("rep")}) {
    args.push_back(a);
  }
  const ToolRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::IniDocument doc = io::IniDocument::load(path("s.ini"));
  ASSERT_EQ(doc.find("global", "decided")->value, "true") << r.out;
  const std::vector<io::TumPose> est = io::readTum(path("traj.tum"));
  const CsvTable rows = readCsv(path("steps.csv"));
  ASSERT_EQ(rows.size(), scenario_.truth.size());
  const std::size_t first = scenario_.truth.size() - est.size();
  ASSERT_GT(first, 0u) << "a pose was written before any decision";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k < first) {
      EXPECT_EQ(rows.at(k, "state"), "INITIALISING") << k;
      EXPECT_TRUE(rows.at(k, "x").empty()) << "no pose while initialising: step " << k;
    } else {
      EXPECT_NE(rows.at(k, "state"), "INITIALISING") << k;
    }
  }
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Pose2D& t = scenario_.truth[first + i];
    EXPECT_NEAR(est[i].t, scenario_.t_ipc[first + i], 1e-6);
    EXPECT_LT(std::hypot(est[i].pose.x - t.x, est[i].pose.y - t.y), 0.1) << "step " << first + i;
  }
  const CsvTable hyp = readCsv(path("hyp.csv"));
  ASSERT_GT(hyp.size(), 0u);
  bool chosen = false;
  for (std::size_t k = 0; k < hyp.size(); ++k) chosen = chosen || hyp.at(k, "state") == "chosen";
  EXPECT_TRUE(chosen) << "the chosen hypothesis is marked";
  std::vector<std::string> names = listDir(path("rep"));
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"decision_cost.png", "decision_score.png",
                                             "hypotheses_converged.png", "hypotheses_start.png",
                                             "trajectory.png"}));
}

TEST_F(LocalizeTool, GlobalOnAMapWithNoFreeCellIsAnErrorNamingTheMap) {
  mapfile::MapData m;
  m.occupancy = sim::rasterize(scenario_.world, 0.05, 1.0);
  for (auto& c : m.occupancy.state) c = field::kOccupied;
  m.field = field::GridField2D::build(m.occupancy, field::FieldParams{});
  m.meta.source = "every cell occupied";
  mapfile::writePmMap(path("full.pmmap"), m);
  auto args = base(path("run.clf"));
  args[1] = path("full.pmmap");
  args.erase(args.begin() + 8, args.begin() + 10);
  args.push_back("--global");
  const ToolRun r = run(args);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "full.pmmap")) << r.err;
  EXPECT_TRUE(has(r.err, "free")) << r.err;
}

TEST_F(LocalizeTool, ReferenceCompassIsUsedAndACarmenLogHasNoneOfItsOwn) {
  auto args = base(path("run.clf"));
  args.erase(args.begin() + 8, args.begin() + 10);
  args.push_back("--global");
  auto with_ref = args;
  with_ref.push_back("--compass");
  with_ref.push_back("reference:" + path("truth.tum"));
  const ToolRun r = run(with_ref);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "compass: made from " + path("truth.tum"))) << r.out;
  EXPECT_TRUE(has(r.out, "decided after")) << r.out;

  auto from_log = args;
  from_log.push_back("--compass");
  from_log.push_back("log");
  const ToolRun l = run(from_log);
  EXPECT_EQ(l.code, 1);
  EXPECT_TRUE(has(l.err, "no compass")) << l.err;

  auto bad = args;
  bad.push_back("--compass");
  bad.push_back("north");
  EXPECT_EQ(run(bad).code, 2);
}

// An observation-only rawlog with scans and no odometry at all: the matcher tracks alone.
TEST_F(LocalizeTool, RawlogWithoutOdometryIsTrackedByTheMatcherAlone) {
  {
    mrpt::io::CFileGZOutputStream f(path("scans.rawlog"));
    auto ar = mrpt::serialization::archiveFrom(f);
    for (std::size_t k = 0; k < scenario_.truth.size(); ++k) {
      sim::ScanParams sp;
      sp.beams = 181;
      sp.seed = static_cast<std::uint32_t>(300 + k);
      const std::vector<double> r = sim::simulateRanges(scenario_.world, scenario_.truth[k], sp);
      mrpt::obs::CObservation2DRangeScan s;
      s.sensorLabel = "LASER";
      s.timestamp = mrpt::Clock::fromDouble(scenario_.t_ipc[k]);
      s.aperture = static_cast<float>(kPi);
      s.rightToLeft = true;
      s.maxRange = 30.0f;
      s.resizeScan(r.size());
      for (std::size_t i = 0; i < r.size(); ++i) {
        s.setScanRange(i, std::isfinite(r[i]) ? static_cast<float>(r[i]) : 30.0f);
        s.setScanRangeValidity(i, std::isfinite(r[i]));
      }
      ar << s;
    }
  }
  const ToolRun r = run(base(path("scans.rawlog")));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "no odometry in the log")) << r.out;
  EXPECT_LT(maxErrorAgainstTruth(), 0.03);
}

TEST_F(LocalizeTool, OutputsAreNotLeftHalfWrittenWhenTheRunFails) {
  // A config error surfaces before any output is opened; nothing appears in the folder.
  writeConfig("typo.ini", "[match]\nlcm = 1\n");
  auto args = base(path("run.clf"));
  args.push_back("--config");
  args.push_back(path("typo.ini"));
  EXPECT_EQ(run(args).code, 1);
  for (const std::string& name : listDir(dir_)) {
    EXPECT_TRUE(name == "map.pmmap" || name == "run.clf" || name == "truth.tum" ||
                name == "typo.ini")
        << "unexpected file " << name;
  }
}

}  // namespace
}  // namespace pm::localize_test
