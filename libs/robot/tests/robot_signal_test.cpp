// pm-robot as a process: SIGUSR1 prints the statistics and it goes on; SIGTERM and SIGINT
// stop it with exit code 0, the session rawlog closed and readable (by MRPT's reader and
// by pm-localize) and the last pose saved whole.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "pm/localize_tool/tool.hpp"
#include "pm/mrpt_io/rawlog.hpp"
#include "pm/robot/last_pose.hpp"
#include "robot_test_util.hpp"

namespace pm::robot {
namespace {

using test_util::data;

struct Stopped {
  int status = -1;
  std::string err;
  std::size_t received = 0;
};

// Starts the pm-robot executable, waits for `before` datagrams, sends SIGUSR1, then
// `sig` after `before` more.
Stopped runAndSignal(const std::string& dir, int sig, std::size_t before) {
  devices::UdpReceiver rx("127.0.0.1", 0);
  const std::string ini = dir + "/robot.ini";
  test::writeFile(ini, data().radish_ini + "\n[robot]\nmap = " + data().map +
                           "\nperiod_ms = 40\n[replay]\nlog = " + data().log300 +
                           "\nspeed = 2\n[udp_out]\nport = " + std::to_string(rx.port()) +
                           "\n[output]\nsession_rawlog = " + dir + "/session.rawlog\n"
                           "[last_pose]\nfile = " + dir + "/last.pose\ninterval_s = 3600\n");
  const std::string err_file = dir + "/stderr.txt";
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::freopen(err_file.c_str(), "w", stderr);
    (void)f;
    execl(PM_ROBOT_EXE, "pm-robot", "--config", ini.c_str(), "--init", "0,0,0", nullptr);
    _exit(127);
  }
  Stopped s;
  const auto wait_for = [&](std::size_t n) {
    for (int i = 0; i < 3000 && s.received < n; ++i) {
      if (rx.receiveWait(10)) ++s.received;
    }
  };
  wait_for(before);
  kill(pid, SIGUSR1);
  wait_for(2 * before);
  kill(pid, sig);
  waitpid(pid, &s.status, 0);
  s.err = test::readFile(err_file);
  return s;
}

void expectCleanStop(const std::string& dir, const Stopped& s) {
  ASSERT_TRUE(WIFEXITED(s.status)) << s.err;
  EXPECT_EQ(WEXITSTATUS(s.status), 0) << s.err;
  EXPECT_GE(s.received, 40u);
  EXPECT_NE(s.err.find("stopping (signal or request)"), std::string::npos) << s.err;
  // The statistics twice: on SIGUSR1 and on exit.
  const std::size_t first = s.err.find("cycle time p50");
  ASSERT_NE(first, std::string::npos) << s.err;
  EXPECT_NE(s.err.find("cycle time p50", first + 1), std::string::npos) << s.err;
  // The last pose: whole and near where the robot was (the Intel start, < 2 m away).
  const auto saved = loadLastPose(dir + "/last.pose");
  ASSERT_TRUE(saved);
  EXPECT_LT(std::hypot(saved->pose.x, saved->pose.y), 2.0);
  // The session rawlog: read to its end without error, scans and odometry in it.
  const mrpt_io::RawlogContents raw = mrpt_io::readRawlog(dir + "/session.rawlog");
  EXPECT_TRUE(raw.error.empty()) << raw.error;
  EXPECT_TRUE(raw.has_odometry);
  std::size_t scans = 0;
  for (const auto& e : raw.events) scans += e.type == mrpt_io::LogEvent::Type::kScan;
  // Every scan the loop took is in it: as many as the steps the exit statistics count.
  const std::size_t at = s.err.rfind("localizer steps ");
  ASSERT_NE(at, std::string::npos) << s.err;
  EXPECT_EQ(scans, std::stoul(s.err.substr(at + 16)));
  EXPECT_GE(scans, 10u);
  test::writeFile(dir + "/localize.ini", data().radish_ini);
  const test::ToolRun r = test::runTool(
      localize_tool::runLocalizeTool, "pm-localize",
      {"--map", data().map, "--log", dir + "/session.rawlog", "--config", dir + "/localize.ini",
       "--init", "0,0,0", "--out", dir + "/again.tum", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(RobotSignals, SigtermFlushesSessionRawlogAndLastPose) {
  const std::string dir = test::makeTempDir("robot_sigterm");
  expectCleanStop(dir, runAndSignal(dir, SIGTERM, 25));
}

TEST(RobotSignals, SigintFlushesSessionRawlogAndLastPose) {
  const std::string dir = test::makeTempDir("robot_sigint");
  expectCleanStop(dir, runAndSignal(dir, SIGINT, 25));
}

}  // namespace
}  // namespace pm::robot
