#pragma once
// Shared by pm-robot's replay tests: a real map and short pieces of a real log (Intel,
// Radish), pm-robot run in-process with its UDP output received by the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pm/devices/udp.hpp"
#include "pm/io/compressed.hpp"
#include "pm/io/tum.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/robot/pose_message.hpp"
#include "pm/robot/tool.hpp"
#include "pm_test_util.hpp"

namespace pm::robot::test_util {

inline const std::string kRadish = std::string(PM_SHARED_DATASETS) + "/radish/";

// The Intel log cut after `scans` FLASER lines (header and ODOM lines kept).
inline std::string cutCarmen(const std::string& text, int scans) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  int n = 0;
  while (n < scans && std::getline(in, line)) {
    out << line << "\n";
    n += line.rfind("FLASER", 0) == 0;
  }
  return out.str();
}

struct Data {
  std::string dir, map, log900, log300, log100, log15, radish_ini;
};

// Built once per test program: the map from the SLAM-corrected keyframes (as the
// dataset tests build it) and the first 900 / 300 / 100 scans of the raw log.
inline const Data& data() {
  static const Data d = [] {
    Data x;
    x.dir = test::makeTempDir("robot_data");
    x.map = x.dir + "/intel.pmmap";
    const test::ToolRun built = test::runTool(
        mapbuild::runMapBuildTool, "pm-map-build",
        {kRadish + "intel-corrected.log.gz", "--out", x.map, "--quiet"});
    EXPECT_EQ(built.code, 0) << built.err;
    const std::string raw = io::readWholeFile(kRadish + "intel.clf.bz2");
    x.log300 = x.dir + "/intel300.clf";
    x.log100 = x.dir + "/intel100.clf";
    x.log900 = x.dir + "/intel900.clf";
    test::writeFile(x.log900, cutCarmen(raw, 900));
    test::writeFile(x.log300, cutCarmen(raw, 300));
    test::writeFile(x.log100, cutCarmen(raw, 100));
    x.log15 = x.dir + "/intel15.clf";
    test::writeFile(x.log15, cutCarmen(raw, 15));
    x.radish_ini = test::readFile(std::string(PM_SOURCE_DIR) + "/configs/radish.ini");
    EXPECT_FALSE(x.radish_ini.empty());
    return x;
  }();
  return d;
}

struct RobotRun {
  int code = -1;
  std::string err;
  std::vector<PoseMessage> messages;  // in arrival order
  std::size_t undecodable = 0;
};

// Writes `ini` (a whole pm-robot config but [udp_out]) with [udp_out] pointed at a
// receiver of the test, runs pm-robot in-process and collects what it publishes.
// `during` runs in the test thread once pm-robot publishes (e.g. to send odometry input).
template <typename During>
RobotRun runRobotConfig(const std::string& dir, const std::string& ini_text,
                        std::vector<std::string> args, During during) {
  devices::UdpReceiver rx("127.0.0.1", 0);
  const std::string ini = dir + "/robot.ini";
  test::writeFile(ini, ini_text + "\n[udp_out]\naddress = 127.0.0.1\nport = " +
                           std::to_string(rx.port()) + "\n");
  args.insert(args.begin(), {"--config", ini});
  RobotRun run;
  std::atomic<bool> done{false};
  std::thread t([&] {
    const test::ToolRun r = test::runTool(runRobotTool, "pm-robot", args);
    run.code = r.code;
    run.err = r.err;
    done = true;
  });
  // The first datagram means pm-robot has opened its inputs (that happens before its loop
  // starts), so what `during` sends is not lost to a port nobody listens on yet.
  const auto keep = [&run](const std::string& d) {
    if (auto m = decodeBinary(d)) {
      run.messages.push_back(*m);
    } else {
      ++run.undecodable;
    }
  };
  for (int i = 0; i < 1000 && !done && run.messages.empty(); ++i) {
    if (auto d = rx.receiveWait(10)) keep(*d);
  }
  during();
  while (true) {
    const bool finished = done;
    while (auto d = rx.receiveWait(finished ? 0 : 20)) keep(*d);
    if (finished) break;
  }
  t.join();
  return run;
}

// Writes `robot_sections` after configs/radish.ini's stage sections and runs it.
template <typename During>
RobotRun runRobot(const std::string& dir, const std::string& robot_sections,
                  std::vector<std::string> args, During during) {
  return runRobotConfig(dir, data().radish_ini + "\n" + robot_sections, std::move(args), during);
}

// Largest position difference between pm-robot's per-step poses and `ref` (pm-localize's
// TUM output) at the same times; `matched` counts the ref poses found among them (a status
// datagram after the last step repeats that step's pose and time; it is compared, not
// counted twice).
inline double maxDifference(const std::vector<PoseMessage>& msgs, const std::vector<io::TumPose>& ref,
                            std::size_t* matched) {
  std::map<long long, Pose2D> by_time;  // the TUM file's times have 6 decimals
  for (const io::TumPose& p : ref) by_time[std::llround(p.t * 1e6)] = p.pose;
  double worst = 0.0;
  std::set<long long> seen;
  for (const PoseMessage& m : msgs) {
    if (!m.pose_valid || m.predicted) continue;
    const auto it = by_time.find(std::llround(m.pose_t_s * 1e6));
    if (it == by_time.end()) continue;
    seen.insert(it->first);
    worst = std::max(worst, std::hypot(m.pose.x - it->second.x, m.pose.y - it->second.y));
  }
  *matched = seen.size();
  return worst;
}

inline RobotRun runRobot(const std::string& dir, const std::string& sections,
                         std::vector<std::string> args) {
  return runRobot(dir, sections, std::move(args), [] {});
}

}  // namespace pm::robot::test_util
