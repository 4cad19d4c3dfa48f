// The loop object driven as a middleware shell drives it (an external feed: the steps
// from callbacks, no sockets, no timer), in the simulated rooms world against the
// simulator's truth: tracking through scan(), what publish() writes, and the runtime
// commands of issue 24 (set pose with a covariance, relocalise seeded or not, switch map),
// with their bad arguments refused and the belief left as it was.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "pm/command/datagram.hpp"
#include "pm/command/verifier.hpp"
#include "pm/devices/udp.hpp"
#include "pm/io/error.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/robot/robot_loop.hpp"
#include "pm/sim/world.hpp"
#include "pm_test_util.hpp"
#include "rooms_scan.hpp"
#include "sim_drive.hpp"

namespace pm::robot {
namespace {

using test::roomsScan;

// The rooms map, optionally in another frame (shifted by dx, dy: the same building as
// another floor's map would place it), with its field capped at d_max.
std::shared_ptr<const mapfile::MapData> roomsMap(double dx = 0.0, double dy = 0.0,
                                                 double d_max = 2.0) {
  auto m = std::make_shared<mapfile::MapData>();
  m->occupancy = test::rooms().occ;
  m->occupancy.geometry.origin_x += dx;
  m->occupancy.geometry.origin_y += dy;
  m->field = field::GridField2D::build(m->occupancy, {d_max});
  return m;
}

Pose2D shifted(const Pose2D& p, double dx, double dy) { return {p.x + dx, p.y + dy, p.theta}; }

class RobotLoopShell : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::makeTempDir("robot_loop");
    cfg_.file = dir_ + "/shell.ini";
    cfg_.output.jsonl = dir_ + "/poses.jsonl";
    cfg_.health.laser_timeout_s = 0.5;
    cfg_.health.laser_lost_s = 5.0;
  }
  std::unique_ptr<RobotLoop> open(std::optional<Pose2D> init) {
    OpenOptions o;
    o.external_feed = true;
    o.map = roomsMap();
    o.map_name = "rooms";
    o.init = init;
    return std::make_unique<RobotLoop>(cfg_, o, log_);
  }
  // Steps k in [from, to) of the drive: odometry, then the scan from `frame`'s truth.
  PoseMessage drive(RobotLoop& loop, std::size_t from, std::size_t to, double dx = 0.0,
                    double dy = 0.0, bool check = true) {
    const auto& path = test::path();
    PoseMessage last;
    for (std::size_t k = from; k < to; ++k) {
      loop.odometry(path[k].t, path[k].odometry);
      const std::optional<PoseMessage> m = loop.scan(roomsScan(path[k].truth, path[k].t, 11 + k));
      EXPECT_TRUE(m.has_value());
      if (!m) continue;
      loop.publish(*m);
      last = *m;
      if (check && m->pose_valid) {
        EXPECT_LT(test::positionError(m->pose, shifted(path[k].truth, dx, dy)), 0.1) << "step " << k;
      }
    }
    return last;
  }

  std::string dir_;
  RobotConfig cfg_;
  std::ostringstream log_;
};

TEST_F(RobotLoopShell, ScansFromCallbacksAreTrackedAndEveryMessageIsLogged) {
  auto loop = open(test::path()[0].truth);
  const PoseMessage last = drive(*loop, 0, 200);
  EXPECT_EQ(last.state, RobotState::kTracking);
  EXPECT_EQ(loop->core().steps(), 200u);
  EXPECT_EQ(loop->published(), 200u);
  // Health on the caller's clock: the status one second after the last scan.
  const PoseMessage stale = loop->status(test::path()[199].t + 1.0);
  EXPECT_EQ(stale.state, RobotState::kPredictOnly);
  loop->close();
  const std::string jsonl = test::readFile(dir_ + "/poses.jsonl");
  EXPECT_EQ(std::count(jsonl.begin(), jsonl.end(), '\n'), 200);
  EXPECT_NE(log_.str().find("planar laser stage"), std::string::npos) << log_.str();
}

TEST_F(RobotLoopShell, SetPoseWithACovarianceTakesEffectAtOnce) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 100);
  // The robot is carried to where the drive is 300 steps later; the shell is told so. The
  // pose refers to the time of the last odometry, from which the next one moves it on
  // (here the odometry of step 400: the drive's, not the carried robot's, but the same
  // increments follow).
  const auto& path = test::path();
  loop->odometry(path[400].t, path[400].odometry);
  Eigen::Matrix3d cov = Eigen::Vector3d(0.01, 0.02, 0.001).asDiagonal();
  loop->setPose(path[400].truth, cov);
  const PoseMessage now = loop->status(path[99].t);  // the laser is not silent yet
  EXPECT_EQ(now.state, RobotState::kTracking);
  EXPECT_EQ(now.reason, "pose set by command");
  EXPECT_EQ(now.pose.x, path[400].truth.x);
  EXPECT_EQ(now.pose.y, path[400].truth.y);
  EXPECT_EQ(now.pose_t_s, path[400].t);
  EXPECT_TRUE(now.covariance.isApprox(cov));  // the covariance given, not init_sigma_*
  drive(*loop, 401, 500);  // tracking from there, on the truth
}

TEST_F(RobotLoopShell, SetPoseRefusesANonFinitePoseOrACovarianceThatIsNotPositiveDefinite) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 50);
  const PoseMessage before = loop->status(test::path()[49].t);
  EXPECT_THROW(loop->setPose({NAN, 1.0, 0.0}), std::invalid_argument);
  Eigen::Matrix3d not_pd = Eigen::Matrix3d::Identity();
  not_pd(2, 2) = -1.0;
  EXPECT_THROW(loop->setPose({1.0, 1.0, 0.0}, not_pd), std::invalid_argument);
  Eigen::Matrix3d asymmetric = Eigen::Matrix3d::Identity();
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(loop->setPose({1.0, 1.0, 0.0}, asymmetric), std::invalid_argument);
  const PoseMessage after = loop->status(test::path()[49].t);
  EXPECT_EQ(after.pose.x, before.pose.x);  // the belief is unchanged
  EXPECT_EQ(after.reason, before.reason);
  drive(*loop, 50, 100);
}

TEST_F(RobotLoopShell, RelocaliseSeededFindsTheRobotAgain) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 50);
  const auto& path = test::path();
  loop->relocalise(shifted(path[49].truth, 0.4, -0.3));
  const PoseMessage now = loop->status(path[49].t);
  EXPECT_EQ(now.state, RobotState::kInitialising);
  EXPECT_FALSE(now.pose_valid);
  EXPECT_EQ(now.reason, "global localisation by command, seeded");
  const PoseMessage last = drive(*loop, 50, 300, 0.0, 0.0, false);
  EXPECT_EQ(last.state, RobotState::kTracking) << last.reason;
  EXPECT_LT(test::positionError(last.pose, path[299].truth), 0.1);
}

TEST_F(RobotLoopShell, RelocaliseWithoutASeedSearchesTheWholeMap) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 20);
  loop->relocalise();
  EXPECT_EQ(loop->status(test::path()[19].t).reason, "global localisation by command");
  // Initial Position Computation over the rooms (METHOD §4), then tracking on the truth.
  const PoseMessage last = drive(*loop, 20, 600, 0.0, 0.0, false);
  EXPECT_EQ(last.state, RobotState::kTracking) << last.reason;
  EXPECT_LT(test::positionError(last.pose, test::path()[599].truth), 0.1);
}

TEST_F(RobotLoopShell, SwitchMapTracksInTheNewMapsFrame) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 100);
  const auto& path = test::path();
  // The next floor's map: the same rooms 100 m east and 50 m north in the site's frame.
  loop->switchMap(roomsMap(100.0, 50.0), "floor 2", shifted(path[99].truth, 100.0, 50.0));
  EXPECT_EQ(loop->mapName(), "floor 2");
  EXPECT_EQ(loop->status(path[99].t).reason, "map switched by command, tracking from the pose given");
  drive(*loop, 100, 200, 100.0, 50.0);
  // A map that the config cannot use (d_max below [match] lc_m) is refused before the
  // switch, and the robot goes on in the map it has.
  EXPECT_THROW(loop->switchMap(roomsMap(0.0, 0.0, 0.1), "narrow", path[199].truth), io::InputError);
  EXPECT_EQ(loop->mapName(), "floor 2");
  drive(*loop, 200, 250, 100.0, 50.0);
  // By file: a .pmmap of the site; a missing one is refused the same way.
  const std::string file = dir_ + "/ground.pmmap";
  mapfile::writePmMap(file, *roomsMap());
  EXPECT_THROW(loop->switchMap(dir_ + "/missing.pmmap", path[249].truth), io::InputError);
  loop->switchMap(file, path[249].truth);
  EXPECT_EQ(loop->mapName(), file);
  drive(*loop, 250, 350);
}

TEST_F(RobotLoopShell, SwitchMapWithoutAPoseLocalisesGlobally) {
  auto loop = open(test::path()[0].truth);
  drive(*loop, 0, 50);
  loop->switchMap(roomsMap(100.0, 50.0), "floor 2");
  EXPECT_FALSE(loop->status(test::path()[49].t).pose_valid);
  const PoseMessage last = drive(*loop, 50, 600, 100.0, 50.0, false);
  EXPECT_EQ(last.state, RobotState::kTracking) << last.reason;
  EXPECT_LT(test::positionError(last.pose, shifted(test::path()[599].truth, 100.0, 50.0)), 0.1);
}

TEST_F(RobotLoopShell, AStopRequestedBeforeOpeningStopsIt) {
  std::atomic<bool> stop{true};
  OpenOptions o;
  o.external_feed = true;
  o.map = roomsMap();
  o.stop = &stop;
  EXPECT_THROW(RobotLoop(cfg_, o, log_), OpenInterrupted);
}

// pm-robot's command input ([command_in]) over loopback: the three commands as datagrams,
// each applied at once and written to the JSON-lines log and the session rawlog; on a keyed
// input a wrong key, a missing tag, a replayed counter and a flipped byte are counted and
// dropped, the belief left as it was.
std::size_t occurrences(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
  return n;
}

class RobotCommandInput : public RobotLoopShell {
 protected:
  std::unique_ptr<RobotLoop> openWithCommands(const std::string& key_hex = "") {
    cfg_.command_in.enabled = true;
    cfg_.command_in.port = 0;  // the kernel's choice: RobotLoop::commandPort()
    cfg_.output.session_rawlog = dir_ + "/session.rawlog";
    if (!key_hex.empty()) {
      cfg_.command_in.key_file = dir_ + "/command.key";
      cfg_.command_in.counter_file = dir_ + "/command.counter";
      test::writeFile(cfg_.command_in.key_file, key_hex + "\n");
    }
    auto loop = open(test::path()[0].truth);
    sender_ = std::make_unique<devices::UdpSender>("127.0.0.1", loop->commandPort());
    return loop;
  }
  // One datagram, then one cycle of the loop (loopback delivers it before send returns).
  void send(RobotLoop& loop, const std::string& bytes) {
    ASSERT_TRUE(sender_->send(bytes));
    loop.poll(RobotLoop::Clock::now());
  }
  static command::PoseWithCovariance pwc(const Pose2D& p, double var_xy, double var_th) {
    command::PoseWithCovariance out;
    out.pose = p;
    out.covariance = Eigen::Vector3d(var_xy, var_xy, var_th).asDiagonal();
    return out;
  }
  std::unique_ptr<devices::UdpSender> sender_;
};

TEST_F(RobotCommandInput, SetPoseRelocaliseAndSwitchMapByNameOverLoopbackAreAppliedAndLogged) {
  mapfile::writePmMap(dir_ + "/floor2.pmmap", *roomsMap(10.0, 0.0));
  cfg_.site_maps["floor2"] = dir_ + "/floor2.pmmap";
  auto loop = openWithCommands();
  drive(*loop, 0, 50);
  const Pose2D there = test::path()[49].truth;
  const Pose2D wrong{there.x + 0.5, there.y - 0.3, there.theta + 0.2};
  const std::string set = command::encodeDatagram({1, command::SetPose{pwc(wrong, 0.04, 0.01)}});
  send(*loop, set + "\n");
  const track::EkfState& s = loop->core().localizer().tracker().state();
  EXPECT_NEAR(s.pose.x, wrong.x, 1e-12);
  EXPECT_NEAR(s.covariance(0, 0), 0.04, 1e-12);
  send(*loop, command::encodeDatagram({2, command::Relocalise{pwc(there, 0.25, 0.1)}}));
  EXPECT_EQ(loop->core().localizer().state(), localize::LocalizerState::kInitialising);
  command::SwitchMap sw{command::SwitchMap::By::kName, "floor2", pwc(shifted(there, 10.0, 0.0), 0.01, 0.003)};
  send(*loop, command::encodeDatagram({3, sw}));
  EXPECT_EQ(loop->mapName(), dir_ + "/floor2.pmmap");
  EXPECT_NEAR(loop->core().localizer().tracker().state().pose.x, there.x + 10.0, 1e-12);
  drive(*loop, 50, 80, 10.0, 0.0);  // tracking in the new map's frame
  // An unknown name is refused by the loop (the datagram itself was valid).
  sw.map = "floor9";
  send(*loop, command::encodeDatagram({4, sw}));
  EXPECT_EQ(loop->mapName(), dir_ + "/floor2.pmmap");
  EXPECT_NE(log_.str().find("SWITCH_MAP refused: no map 'floor9' in [maps]"), std::string::npos) << log_.str();
  ASSERT_NE(loop->commandCounters(), nullptr);
  EXPECT_EQ(loop->commandCounters()->accepted, 4u);
  loop->close();
  // Each accepted command once in the JSON-lines log and in the session rawlog, as sent.
  const std::string jsonl = test::readFile(dir_ + "/poses.jsonl");
  const std::string rawlog = test::readFile(dir_ + "/session.rawlog");
  EXPECT_NE(jsonl.find(R"({"v":1,"command":")" + set + "\",\"t\":"), std::string::npos);
  for (const std::string verb : {" SET_POSE ", " RELOCALISE ", " SWITCH_MAP NAME floor2 "}) {
    EXPECT_EQ(occurrences(jsonl, verb), 1u) << verb;
    EXPECT_EQ(occurrences(rawlog, verb), 1u) << verb;
  }
  EXPECT_EQ(occurrences(jsonl, "floor9"), 0u);
  EXPECT_NE(log_.str().find("command input on UDP 127.0.0.1:"), std::string::npos);
}

TEST_F(RobotCommandInput, KeyedInputDropsWrongKeyMissingTagReplayedCounterAndFlippedByte) {
  std::vector<std::uint8_t> key, other;  // 00 01 .. 1f, and 01 02 .. 20
  for (int i = 0; i < 32; ++i) {
    key.push_back(static_cast<std::uint8_t>(i));
    other.push_back(static_cast<std::uint8_t>(i + 1));
  }
  auto loop = openWithCommands("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
  drive(*loop, 0, 20);
  const Pose2D before = loop->core().localizer().tracker().state().pose;
  const auto body = [](std::uint64_t n) {
    return command::encodeDatagram({n, command::Relocalise{}});
  };
  send(*loop, command::signDatagram(body(5), other));  // another key
  send(*loop, body(5));                                // no tag
  std::string flipped = command::signDatagram(body(6), key);
  flipped[flipped.find("RELOCALISE") + 1] ^= 0x01;     // one bit of the body
  send(*loop, flipped);
  const command::CommandCounters& c = *loop->commandCounters();
  EXPECT_EQ(c.bad_tag, 2u);
  EXPECT_EQ(c.missing_tag, 1u);
  EXPECT_EQ(c.accepted, 0u);
  EXPECT_EQ(loop->core().localizer().state(), localize::LocalizerState::kTracking);
  EXPECT_EQ(loop->core().localizer().tracker().state().pose.x, before.x);
  send(*loop, command::signDatagram(body(7), key));    // the right key
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(loop->core().localizer().state(), localize::LocalizerState::kInitialising);
  send(*loop, command::signDatagram(body(7), key));    // the same datagram again
  send(*loop, command::signDatagram(body(3), key));    // an older counter
  EXPECT_EQ(c.replayed, 2u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.dropped(), 5u);
  loop->close();
  EXPECT_NE(log_.str().find("command input: received 6, accepted 1, dropped 5"), std::string::npos)
      << log_.str();
}

// The counter is kept across a restart of pm-robot: a datagram captured before the restart
// is refused after it, and the next command of the sender is accepted.
TEST_F(RobotCommandInput, ACommandCapturedBeforeARestartIsRefusedAfterIt) {
  const std::vector<std::uint8_t> key(32, 0x5a);
  std::string hex;
  for (int i = 0; i < 32; ++i) hex += "5a";
  const auto signed_body = [&](std::uint64_t n) {
    return command::signDatagram(command::encodeDatagram({n, command::Relocalise{}}), key);
  };
  const std::string captured = signed_body(1000);
  {
    auto loop = openWithCommands(hex);
    drive(*loop, 0, 10);
    send(*loop, captured);
    EXPECT_EQ(loop->commandCounters()->accepted, 1u);
    loop->close();
  }
  EXPECT_EQ(test::readFile(dir_ + "/command.counter"), "pm-robot command counter v1\n1000\n");
  auto loop = openWithCommands(hex);  // the restart: a new loop on the same files
  drive(*loop, 0, 10);
  send(*loop, captured);
  const command::CommandCounters& c = *loop->commandCounters();
  EXPECT_EQ(c.replayed, 1u);
  EXPECT_EQ(c.accepted, 0u);
  EXPECT_EQ(loop->core().localizer().state(), localize::LocalizerState::kTracking);
  send(*loop, signed_body(1001));
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(loop->core().localizer().state(), localize::LocalizerState::kInitialising);
  loop->close();
  EXPECT_EQ(test::readFile(dir_ + "/command.counter"), "pm-robot command counter v1\n1001\n");
}

// A counter file that is not one stops pm-robot at start, naming the file and the line: it
// would otherwise start with no replay protection.
TEST_F(RobotCommandInput, AnInvalidCounterFileIsNamedAtStart) {
  test::writeFile(dir_ + "/command.counter", "pm-robot command counter v1\ntwelve\n");
  const std::string e = test::thrownMessage<io::InputError>([&] { openWithCommands(std::string(64, 'a')); });
  EXPECT_NE(e.find(dir_ + "/command.counter"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  test::writeFile(dir_ + "/command.counter", "pm-robot last pose v1\n1\n");
  const std::string h = test::thrownMessage<io::InputError>([&] { openWithCommands(std::string(64, 'a')); });
  EXPECT_NE(h.find("line 1"), std::string::npos) << h;
}

TEST(RobotCommandConfig, AnInputBeyondLoopbackWithoutAKeyIsRefused) {
  const std::string dir = test::makeTempDir("robot_cmd_cfg");
  test::writeFile(dir + "/r.ini", "[robot]\nmap = m.pmmap\n[replay]\nlog = l.clf\n"
                                  "[command_in]\nenabled = true\naddress = 0.0.0.0\n");
  const std::string e = test::thrownMessage<io::ConfigError>([&] { loadRobotConfig(dir + "/r.ini"); });
  EXPECT_NE(e.find("key_file"), std::string::npos) << e;
  EXPECT_NE(e.find("beyond loopback"), std::string::npos) << e;
  test::writeFile(dir + "/r.ini", "[robot]\nmap = m.pmmap\n[replay]\nlog = l.clf\n"
                                  "[command_in]\nenabled = true\naddress = 0.0.0.0\nkey_file = k.key\n"
                                  "counter_file = state/k.counter\n"
                                  "[maps]\nfloor2 = maps/f2.pmmap\n");
  const RobotConfig c = loadRobotConfig(dir + "/r.ini");
  EXPECT_EQ(c.command_in.key_file, dir + "/k.key");
  EXPECT_EQ(c.command_in.counter_file, dir + "/state/k.counter");
  EXPECT_EQ(c.site_maps.at("floor2"), dir + "/maps/f2.pmmap");
}

}  // namespace
}  // namespace pm::robot
