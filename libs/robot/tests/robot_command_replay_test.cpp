// A commanded session replayed through pm-localize (docs/robot.md, "Runtime commands"):
// the loop object in the simulated rooms world is told a wrong pose (a kidnapped belief)
// and later to relocalise; its session rawlog, replayed by pm-localize, gives the loop's
// own published poses, scan for scan: the commands are in the log and applied again where
// they were. A session that switched maps by command (another floor's map, by name and by
// path) replays the same way with the maps given to pm-localize.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "pm/io/tum.hpp"
#include "pm/localize_tool/tool.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/robot/robot_loop.hpp"
#include "pm/sim/world.hpp"
#include "pm_test_util.hpp"
#include "rooms_scan.hpp"
#include "sim_drive.hpp"

namespace pm::robot {
namespace {

using test::roomsScan;

command::PoseWithCovariance pwc(const Pose2D& p, double var_xy, double var_th) {
  command::PoseWithCovariance out;
  out.pose = p;
  out.covariance = Eigen::Vector3d(var_xy, var_xy, var_th).asDiagonal();
  return out;
}

// The largest distance between pm-localize's poses and the loop's, over the scans where the
// loop published a valid pose; every such scan must have a pose in the replay.
double worstDifference(const std::map<long, PoseMessage>& published,
                       const std::vector<io::TumPose>& again) {
  std::size_t matched = 0, valid = 0;
  double worst = 0.0;
  for (const auto& [t_us, m] : published) valid += m.pose_valid ? 1 : 0;
  for (const io::TumPose& p : again) {
    const auto it = published.find(std::lround(p.t * 1e6));
    if (it == published.end() || !it->second.pose_valid) continue;
    ++matched;
    worst = std::max(worst, std::hypot(p.pose.x - it->second.pose.x, p.pose.y - it->second.pose.y));
  }
  EXPECT_EQ(matched, valid);
  return worst;
}

// The rooms map, or the second floor's map as the site places it (dx east of the first).
std::shared_ptr<mapfile::MapData> roomsMap(double dx) {
  auto map = std::make_shared<mapfile::MapData>();
  map->occupancy = test::rooms().occ;
  map->occupancy.geometry.origin_x += dx;
  map->field = field::GridField2D::build(map->occupancy, {2.0});
  return map;
}

TEST(RobotCommandReplay, ACommandedSessionReplayedByPmLocalizeGivesTheSamePoses) {
  const std::string dir = test::makeTempDir("robot_cmd_replay");
  const auto& path = test::path();
  const auto map = roomsMap(0.0);
  mapfile::writePmMap(dir + "/rooms.pmmap", *map);
  RobotConfig cfg;
  cfg.file = dir + "/shell.ini";
  cfg.output.session_rawlog = dir + "/session.rawlog";
  std::ostringstream log;
  OpenOptions o;
  o.external_feed = true;
  o.map = map;
  o.init = path[0].truth;
  RobotLoop loop(cfg, o, log);
  std::map<long, PoseMessage> published;  // by the scan's time in microseconds
  const auto drive = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      loop.odometry(path[k].t, path[k].odometry);
      const std::optional<PoseMessage> m = loop.scan(roomsScan(path[k].truth, path[k].t, 11 + k));
      ASSERT_TRUE(m);
      published[std::lround(path[k].t * 1e6)] = *m;
    }
  };
  drive(0, 40);
  const Pose2D wrong{path[39].truth.x + 2.0, path[39].truth.y - 1.0, path[39].truth.theta + 0.5};
  ASSERT_TRUE(loop.apply(command::SetPose{pwc(wrong, 1e-4, 1e-4)}, 1).accepted);
  drive(40, 70);
  ASSERT_TRUE(loop.apply(command::Relocalise{pwc(path[69].truth, 0.25, 0.1)}, 2).accepted);
  drive(70, 160);
  loop.close();
  // The kidnapped belief was one: the poses after the command are off until the relocalise.
  double off = 0.0;
  for (std::size_t k = 40; k < 70; ++k) {
    const PoseMessage& m = published.at(std::lround(path[k].t * 1e6));
    if (m.pose_valid) off = std::max(off, test::positionError(m.pose, path[k].truth));
  }
  EXPECT_GT(off, 0.5);

  const auto replay = [&](const std::string& rawlog, const std::string& out) {
    const test::ToolRun r = test::runTool(
        localize_tool::runLocalizeTool, "pm-localize",
        {"--map", dir + "/rooms.pmmap", "--log", rawlog, "--init",
         std::to_string(path[0].truth.x) + "," + std::to_string(path[0].truth.y) + "," +
             std::to_string(rad2deg(path[0].truth.theta)),
         "--out", out, "--quiet"});
    EXPECT_EQ(r.code, 0) << r.err;
    return io::readTum(out);
  };
  const std::vector<io::TumPose> again = replay(dir + "/session.rawlog", dir + "/again.tum");
  // Every pose the loop published comes back at the same scan (worstDifference checks).
  // Not bit for bit: MRPT stores a scan's aperture as a float (1e-8 rad), which RPROP
  // amplifies for a few scans (robot_replay_test's session replay); measured here 0.33 mm
  // at worst, around the relocalisation. The kidnap is 2 m.
  const double worst = worstDifference(published, again);
  EXPECT_LE(worst, 1e-3);
  std::cout << "commanded session through pm-localize: " << again.size() << " poses, max difference "
            << worst << " m\n";
}

TEST(RobotCommandReplay, ASessionThatSwitchedMapsReplaysWithTheSiteMapsGiven) {
  const std::string dir = test::makeTempDir("robot_cmd_switch");
  const auto& path = test::path();
  mapfile::writePmMap(dir + "/rooms.pmmap", *roomsMap(0.0));
  mapfile::writePmMap(dir + "/floor2.pmmap", *roomsMap(10.0));
  RobotConfig cfg;
  cfg.file = dir + "/shell.ini";
  cfg.output.session_rawlog = dir + "/session.rawlog";
  cfg.site_maps["floor2"] = dir + "/floor2.pmmap";
  std::ostringstream log;
  OpenOptions o;
  o.external_feed = true;
  o.map = roomsMap(0.0);
  o.init = path[0].truth;
  RobotLoop loop(cfg, o, log);
  std::map<long, PoseMessage> published;
  double dx = 0.0;  // the frame of the map in use
  const auto drive = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      loop.odometry(path[k].t, path[k].odometry);
      const std::optional<PoseMessage> m = loop.scan(roomsScan(path[k].truth, path[k].t, 11 + k));
      ASSERT_TRUE(m);
      if (m->pose_valid) {
        const Pose2D truth{path[k].truth.x + dx, path[k].truth.y, path[k].truth.theta};
        EXPECT_LT(test::positionError(m->pose, truth), 0.1) << "step " << k;
      }
      published[std::lround(path[k].t * 1e6)] = *m;
    }
  };
  drive(0, 40);
  const Pose2D up{path[39].truth.x + 10.0, path[39].truth.y, path[39].truth.theta};
  using By = command::SwitchMap::By;
  ASSERT_TRUE(loop.apply(command::SwitchMap{By::kName, "floor2", pwc(up, 0.01, 0.003)}, 1).accepted);
  dx = 10.0;
  drive(40, 90);
  ASSERT_TRUE(loop.apply(command::SwitchMap{By::kPath, dir + "/rooms.pmmap", pwc(path[89].truth, 0.01, 0.003)}, 2).accepted);
  dx = 0.0;
  drive(90, 140);
  loop.close();

  const auto replay = [&](std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args{"--map", dir + "/rooms.pmmap", "--log", dir + "/session.rawlog",
                                  "--init",
                                  std::to_string(path[0].truth.x) + "," +
                                      std::to_string(path[0].truth.y) + "," +
                                      std::to_string(rad2deg(path[0].truth.theta)),
                                  "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::runTool(localize_tool::runLocalizeTool, "pm-localize", args);
  };
  // Without the name's map the replay stops at the command, naming it and the option.
  const test::ToolRun bare = replay({}, dir + "/bare.tum");
  EXPECT_EQ(bare.code, 1);
  EXPECT_NE(bare.err.find("SWITCH_MAP NAME floor2"), std::string::npos) << bare.err;
  EXPECT_NE(bare.err.find("--site-map floor2=FILE"), std::string::npos) << bare.err;
  EXPECT_FALSE(test::fileExists(dir + "/bare.tum"));
  const test::ToolRun r = replay({"--site-map", "floor2=" + dir + "/floor2.pmmap"}, dir + "/again.tum");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("map switched by command to " + dir + "/floor2.pmmap"), std::string::npos)
      << r.out;
  // As in the session without switches above: MRPT's float aperture, amplified by RPROP.
  EXPECT_LE(worstDifference(published, io::readTum(dir + "/again.tum")), 1e-3);
}

}  // namespace
}  // namespace pm::robot
