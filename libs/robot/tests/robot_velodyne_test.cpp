// pm-robot with a live VLP-16 through MRPT's own CVelodyneScanner, without a lidar: a
// simulated lidar run (pm-simulate robvigil --sensor lidar3d in
// ../shared/datasets/octomap/geb079.bt) is encoded as the sensor's UDP packets by the
// tests' encoder (libs/devices/tests/vlp16_encoder.hpp) into a pcap file, which the
// [velodyne] grabber section plays (pcap_input) through the real driver into pm-robot's
// loop (RobotLoop, polled as runRobot polls it) with configs/lidar3d.ini's stages. The
// test is the robot's base: it gives the loop the run's odometry as [odometry_in] would,
// up to the end of the sweep the driver plays next, as a base sending odometry in real
// time does. The published poses follow the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <thread>

#include "pm/config/config.hpp"
#include "pm/devices/mrpt_velodyne.hpp"
#include "pm/devices/udp.hpp"
#include "pm/io/tum.hpp"
#include "pm/localize/localizer.hpp"
#include "pm/mapfile/pmmap.hpp"
#include "pm/mapbuild/tool.hpp"
#include "pm/replay/replay.hpp"
#include "pm/robot/pose_message.hpp"
#include "pm/robot/robot_config.hpp"
#include "pm/robot/robot_loop.hpp"
#include "pm/sensor_stage/sensor_stage.hpp"
#include "pm/sim_robvigil/simulate.hpp"
#include "pm_test_util.hpp"
#include "robot_test_util.hpp"
#include "velodyne_fixture.hpp"
#include "vlp16_encoder.hpp"

namespace pm::robot {
namespace {

namespace v = test::vlp16;
const std::string kGeb079 = std::string(PM_SHARED_DATASETS) + "/octomap/geb079.bt";
const std::string kLidarIni = std::string(PM_SOURCE_DIR) + "/configs/lidar3d.ini";
// The $GPRMC hour the position packet gives: the turns are stamped 2026-01-01 00:00:00 UTC
// plus the packets' microseconds since the top of the hour, which count from 1 s before
// the simulator's first sweep (its log's clock is another epoch's).
constexpr double kHourStart = 1767225600.0;
constexpr int kPerTurn = 1800;  // the simulator's 0.2 deg firings

// The simulator's sweeps (sensor frame, stamped at their end) -> the VLP-16's firings:
// each return goes to its firing (azimuth / 0.2 deg) and its laser (elevation); firing i
// of the sweep ending at t was fired at t - 0.1 + i x 0.1 / 1800 s, as the simulator
// fires. Then the first packet of one more turn, which closes the last.
std::vector<v::Firing> firingsOf(const std::vector<const replay::ReplayEvent*>& sweeps, double base,
                                 std::size_t* unplaced) {
  std::vector<v::Firing> f;
  for (const replay::ReplayEvent* e : sweeps) {
    const std::size_t first = f.size();
    for (int i = 0; i < kPerTurn; ++i) {
      v::Firing x;
      x.t_s = e->t - base - 0.1 + i * (0.1 / kPerTurn);
      x.azimuth_cdeg = i * 20;
      f.push_back(x);
    }
    const PointCloud& p = e->sweep.points;
    for (Eigen::Index c = 0; c < p.cols(); ++c) {
      const double r = p.col(c).norm();
      double az = std::atan2(-p(1, c), p(0, c)) * 180.0 / kPi;
      if (az < 0) az += 360.0;
      const int laser = v::laserOf(std::asin(p(2, c) / r) * 180.0 / kPi);
      if (laser < 0) {
        ++*unplaced;
        continue;
      }
      f[first + std::size_t(std::lround(az / 0.2) % kPerTurn)].range_m[laser] = r;
    }
  }
  for (int i = 0; i < v::kFiringsPerPacket; ++i) {
    v::Firing x;
    x.t_s = f.back().t_s + 0.1 / kPerTurn;
    x.azimuth_cdeg = i * 20;
    f.push_back(x);
  }
  return f;
}

struct Errors {
  double mean_m = 0, max_m = 0, mean_heading_deg = 0;
  std::size_t steps = 0;
};

// A rawlog through the stage and the Localizer in process (the rawlog path, as
// pm-localize runs it) from `start`, sweep k against truth[k]: the simulator's rawlog (the
// figure the live path is held to) or pm-robot's session rawlog.
Errors rawlogPath(const std::string& rawlog, const std::string& map_path, const std::vector<Pose2D>& truth,
                  const Pose2D& start) {
  const config::LocalizeConfig cfg = config::loadLocalizeConfig(kLidarIni);
  const replay::ReplayLog log = replay::loadReplayLog(rawlog, cfg.replay, {true, ""});
  const mapfile::MapData map = mapfile::readPmMap(map_path);
  const auto stage = sensor_stage::makeSensorStage(cfg, {});
  localize::Localizer loc(map.matchField(), map.occupancy, cfg.localizer);
  Errors r;
  std::size_t k = 0;
  for (const replay::ReplayEvent& e : log.events) {
    if (e.type == replay::ReplayEvent::Type::kOdometry) loc.addOdometry(e.t, e.odometry);
    if (!stage->isStep(e) || k >= truth.size()) continue;
    if (k == 0) loc.startTracking(start, false);
    const localize::LocalizerStep st = loc.addScan(e.t, sensor_stage::stepPoints(*stage, e, log.file));
    const Pose2D& gt = truth[k++];
    if (!st.pose_valid) continue;
    const double d = std::hypot(st.estimate.pose.x - gt.x, st.estimate.pose.y - gt.y);
    r.mean_m += d;
    r.max_m = std::max(r.max_m, d);
    r.mean_heading_deg += rad2deg(std::abs(std::remainder(st.estimate.pose.theta - gt.theta, 2 * kPi)));
    ++r.steps;
  }
  r.mean_m /= double(std::max<std::size_t>(r.steps, 1));
  r.mean_heading_deg /= double(std::max<std::size_t>(r.steps, 1));
  return r;
}

std::string buildMap(const std::string& dir) {
  const test::ToolRun r =
      test::runTool(mapbuild::runMapBuildTool, "pm-map-build", {kGeb079, "--out", dir + "/band.pmmap", "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  return dir + "/band.pmmap";
}

// A simulated lidar run and what the test takes from it.
struct SimRun {
  std::string dir, map;
  std::vector<io::TumPose> truth;
  replay::ReplayLog log;
  std::vector<const replay::ReplayEvent*> sweeps, odometry;
  double base = 0;  // the simulator's time at the hour's start
  std::vector<Pose2D> truthAtSweeps() const {
    std::vector<Pose2D> out;
    for (const replay::ReplayEvent* e : sweeps) out.push_back(truthAt(e->t)->pose);
    return out;
  }
  const io::TumPose* truthAt(double t) const {
    const auto at = std::find_if(truth.begin(), truth.end(),
                                 [&](const io::TumPose& p) { return std::abs(p.t - t) < 1e-6; });
    return at == truth.end() ? nullptr : &*at;
  }
};

// geb079, 4 s at 1 m/s, 25 people, seed 1: the lidar only; its map; its pcap file.
void simulateRun(SimRun& r) {
  r.dir = std::filesystem::path(test::makeTempDir("robot_velodyne")).lexically_normal().string();
  sim_robvigil::SimParams sp;
  sp.sensor = sim_robvigil::SimSensor::kLidar3D;
  sp.seconds = 4.0;
  sp.people = 25;
  sp.seed = 1;
  sp.speed_m_s = 1.0;
  sp.planar_laser = false;
  sim_robvigil::simulate(kGeb079, r.dir, sp);
  r.map = buildMap(r.dir);
  r.truth = io::readTum(r.dir + "/truth.tum");
  r.log = replay::loadReplayLog(r.dir + "/log.rawlog", config::loadLocalizeConfig(kLidarIni).replay,
                                {true, ""});
  for (const replay::ReplayEvent& e : r.log.events) {
    if (e.type == replay::ReplayEvent::Type::kPoints) r.sweeps.push_back(&e);
    if (e.type == replay::ReplayEvent::Type::kOdometry) r.odometry.push_back(&e);
  }
  ASSERT_EQ(r.sweeps.size(), 40u);  // 4 s at 10 Hz
  r.base = std::floor(r.sweeps[0]->t) - 1.0;
  std::size_t unplaced = 0;
  std::vector<v::Datagram> pcap{{0.0, v::kPositionPort, v::positionPacket(0.0, 1, 1, 26, 0)}};
  for (v::Packet& p : v::encodeData(firingsOf(r.sweeps, r.base, &unplaced))) {
    pcap.push_back({0.0, v::kDataPort, std::move(p)});
  }
  EXPECT_EQ(unplaced, 0u);  // every simulated return is on one of the 16 lasers
  v::writePcap(r.dir + "/run.pcap", pcap);
}

// The encoder's oracle on the simulated data: MRPT's generatePointCloud of the first
// sweep's packets gives back the simulator's returns within the encoding's resolution,
// 2 mm (rounded: 1 mm) in range and 0.01 deg in azimuth and elevation, with what MRPT
// does to any VLP-16 stream (libs/devices/tests/mrpt_velodyne_test.cpp): only the first
// firing of each block, laser k placed 5k/6 x 0.01 deg on (the laser timing), its sine
// table's up to 0.01 deg; nothing closer than 1 m.
void expectFirstSweepDecodes(const SimRun& r) {
  const PointCloud& p = r.sweeps[0]->sweep.points;
  std::map<std::pair<int, int>, double> sim;  // (firing, laser) -> range: the packets' order
  for (Eigen::Index c = 0; c < p.cols(); ++c) {
    const double range = p.col(c).norm();
    double az = std::atan2(-p(1, c), p(0, c)) * 180.0 / kPi;
    if (az < 0) az += 360.0;
    const int laser = v::laserOf(std::asin(p(2, c) / range) * 180.0 / kPi);
    sim[{int(std::lround(az / 0.2) % kPerTurn), laser}] = range;
  }
  std::size_t unplaced = 0;
  const std::vector<v::Packet> packets = v::encodeData(firingsOf({r.sweeps[0]}, r.base, &unplaced));
  const mrpt::obs::CObservationVelodyneScan obs =
      devices::velodyne_fixture::decoded(packets, 0, kPerTurn / v::kFiringsPerPacket);
  const auto& pc = obs.point_cloud;
  std::size_t n = 0;
  double worst_range = 0, worst_az = 0, worst_el = 0;
  for (const auto& [key, range] : sim) {
    const auto [firing, k] = key;
    if (firing % 2 == 1 || range < obs.minRange) continue;
    ASSERT_LT(n, pc.size());
    const double x = pc.x[n], y = pc.y[n], z = pc.z[n], d = std::sqrt(x * x + y * y + z * z);
    const int timing_cdeg = (5 * k + 3) / 6;  // 5k/6 units rounded half up, as MRPT rounds
    const double want_az = (firing * 20 + timing_cdeg) / 100.0;
    worst_range = std::max(worst_range, std::abs(d - range));
    worst_az = std::max(worst_az, std::abs(std::remainder(std::atan2(-y, x) * 180.0 / kPi - want_az, 360.0)));
    worst_el = std::max(worst_el, std::abs(std::asin(z / d) * 180.0 / kPi - v::elevationDeg(k)));
    ++n;
  }
  EXPECT_EQ(n, pc.size());
  EXPECT_GT(n, 10000u);  // about half the sweep's ~28,000 returns
  EXPECT_LE(worst_range, 0.001 + 1e-4);  // float32 coordinates at up to 100 m
  EXPECT_LE(worst_az, 0.01 + 1e-4);
  EXPECT_LE(worst_el, 0.01);
  std::printf("first simulated sweep through MRPT's decoder: %zu of %zu returns, range %.2e m, azimuth "
              "%.4f deg, elevation %.4f deg\n", n, sim.size(), worst_range, worst_az, worst_el);
}

// Simulated and encoded once for the test binary.
const SimRun& simulatedRun() {
  static SimRun r;
  if (r.sweeps.empty()) simulateRun(r);
  return r;
}

// The grabber section that plays the run's pcap file once, a turn every delay_ms.
std::string velodyneSections(const SimRun& r, int delay_ms) {
  return "[lidar_source]\nsection = velodyne\n[velodyne]\ndriver = CVelodyneScanner\nmodel = VLP16\n"
         "pcap_input = " + r.dir + "/run.pcap\npcap_read_once = true\npcap_read_full_scan_delay_ms = " +
         std::to_string(delay_ms) + "\npose_z = 1.0\n";  // the simulator's mount
}

// pm-robot's loop with the [velodyne] section playing the run's pcap file, polled as
// runRobot polls it; the test gives the odometry up to the end of the sweep the driver
// plays next. The published steps (the status of a cycle without one, on the wall clock,
// left out).
std::vector<PoseMessage> runLoop(const SimRun& r, std::size_t* bursts, std::string* err_text) {
  devices::UdpReceiver poses("127.0.0.1", 0);
  test::writeFile(r.dir + "/robot.ini",
                  test::readFile(kLidarIni) + "\n[robot]\nmap = " + r.map + "\nsource = live\nperiod_ms = 20\n" +
                      "[udp_out]\nport = " + std::to_string(poses.port()) + "\n[usb]\nwatch = false\n" +
                      velodyneSections(r, 100) + "[output]\nsession_rawlog = " + r.dir + "/session.rawlog\n");
  OpenOptions opt;
  opt.init = r.truthAt(r.sweeps[0]->t)->pose;  // the truth at the first sweep's end
  std::ostringstream err;
  RobotLoop loop(loadRobotConfig(r.dir + "/robot.ini"), opt, err);
  std::size_t next = 0;
  const auto feedTo = [&](double t) {  // the base's odometry up to t (simulator time)
    for (; next < r.odometry.size() && r.odometry[next]->t <= t + 1e-9; ++next) {
      loop.odometry(kHourStart + r.odometry[next]->t - r.base, r.odometry[next]->odometry);
    }
  };
  feedTo(r.sweeps[0]->t);
  std::vector<PoseMessage> steps;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (loop.core().steps() < r.sweeps.size() && std::chrono::steady_clock::now() < deadline) {
    const std::size_t before = loop.core().steps();
    const auto now = std::chrono::steady_clock::now();
    loop.endCycle(now, loop.poll(now));
    const std::size_t after = loop.core().steps();
    if (after > before + 1) ++*bursts;  // two sweeps in one cycle: the second had less odometry
    if (after > before && after < r.sweeps.size()) feedTo(r.sweeps[after]->t);
    while (const auto d = poses.receive()) {
      const std::optional<PoseMessage> m = decodeBinary(*d);
      if (m && m->pose_valid && m->stamp_s < kHourStart + 3600.0) steps.push_back(*m);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  loop.close();
  *err_text = err.str();
  return steps;
}

TEST(RobotVelodyne, Vlp16PcapThroughMrptsDriverLocalisesAlongTheTruth) {
  const SimRun& r = simulatedRun();
  ASSERT_EQ(r.sweeps.size(), 40u);
  expectFirstSweepDecodes(r);
  std::size_t bursts = 0;
  std::string err;
  const std::vector<PoseMessage> steps = runLoop(r, &bursts, &err);
  EXPECT_NE(err.find("lidar [velodyne] CVelodyneScanner open"), std::string::npos) << err;
  ASSERT_EQ(steps.size(), r.sweeps.size()) << err;
  // Step j against the truth at the end of sweep j: the estimate is the pose at the newest
  // odometry the sweep came with (its end; pm/sensors/lidar3d.hpp). The turn itself is
  // stamped at its last point, within the sweep.
  Errors got;
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const PoseMessage& m = steps[j];
    const double t = m.stamp_s - kHourStart + r.base;
    const io::TumPose* at = r.truthAt(r.sweeps[j]->t);
    ASSERT_NE(at, nullptr) << "no truth at sweep " << j;
    ASSERT_TRUE(t > r.sweeps[j]->t - 0.1 && t <= r.sweeps[j]->t) << "step " << j << " at " << t;
    const double e = std::hypot(m.pose.x - at->pose.x, m.pose.y - at->pose.y);
    got.mean_m += e / double(steps.size());
    got.max_m = std::max(got.max_m, e);
    const double heading = std::abs(std::remainder(m.pose.theta - at->pose.theta, 2 * kPi));
    got.mean_heading_deg += rad2deg(heading) / double(steps.size());
  }
  const Pose2D start = r.truthAt(r.sweeps[0]->t)->pose;
  const Errors rawlog = rawlogPath(r.dir + "/log.rawlog", r.map, r.truthAtSweeps(), start);
  std::printf("the same run's rawlog through the stage: mean %.4f m, max %.4f m, mean heading %.3f deg\n",
              rawlog.mean_m, rawlog.max_m, rawlog.mean_heading_deg);
  // pm-robot's session rawlog of the run (the live sweeps as CObservationPointCloud, their
  // times from the azimuth) replays along the truth too.
  const Errors session = rawlogPath(r.dir + "/session.rawlog", r.map, r.truthAtSweeps(), start);
  std::printf("pm-robot's session rawlog through the stage: %zu steps, mean %.4f m, max %.4f m, "
              "mean heading %.3f deg\n", session.steps, session.mean_m, session.max_m, session.mean_heading_deg);
  EXPECT_EQ(session.steps, r.sweeps.size());
  EXPECT_LE(session.mean_m, 0.012);  // measured 0.0067 m (times from the azimuth, below)
  std::printf("pm-robot, VLP-16 pcap through CVelodyneScanner, geb079 4 s at 1 m/s, 25 people: %zu steps, "
              "mean %.4f m, max %.4f m, mean heading %.3f deg (cycles with two sweeps: %zu)\n",
              steps.size(), got.mean_m, got.max_m, got.mean_heading_deg, bursts);
  // With configs/lidar3d.ini's calibrated stage the rawlog path gives 0.0051 m, max 0.0163
  // m, 0.054 deg on this run; through the packets 0.0057 m, max 0.0118 m, 0.098 deg (before
  // the tracker's own Lc: 0.0083 / 0.0131 m). The heading is worse through the packets
  // because MRPT's decoder reads one of the two firings of each block (half the returns,
  // 0.4 deg apart) and places laser k 5k/6 x 0.01 deg further on than the simulator fired
  // it (the VLP-16's laser timing: up to 0.13 deg for the upper beams the band holds, a
  // turn of the cloud the heading takes). The bounds leave about 75 % above that for
  // another machine's timing (a cycle with two sweeps): a tracked run within a centimetre.
  EXPECT_LE(got.mean_m, 0.01);
  EXPECT_LE(got.mean_heading_deg, 0.17);
  EXPECT_LE(got.max_m, 0.025);
}

// The pm-robot program (runRobot, as from the command line) with the same pcap file and no
// odometry: the driver opens, every turn is a step and is published, the end of the file
// is reported, the statistics count the sweeps, the exit is clean.
TEST(RobotVelodyne, PmRobotPlaysThePcapFile) {
  const SimRun& r = simulatedRun();
  ASSERT_EQ(r.sweeps.size(), 40u);
  const std::string dir = test::makeTempDir("robot_velodyne_tool");
  const Pose2D start = r.truthAt(r.sweeps[0]->t)->pose;
  char init[96];
  std::snprintf(init, sizeof init, "%.6f,%.6f,%.6f", start.x, start.y, rad2deg(start.theta));
  const test_util::RobotRun run = test_util::runRobotConfig(
      dir,
      test::readFile(kLidarIni) + "\n[robot]\nmap = " + r.map + "\nsource = live\nperiod_ms = 100\n" +
          "[usb]\nwatch = false\n" + velodyneSections(r, 20),
      {"--init", init, "--duration", "3"}, [] {});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("lidar [velodyne] CVelodyneScanner open"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("[velodyne] CVelodyneScanner stopped: the end of pcap_input"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("lidar sweeps 40 (dropped by the driver's queue 0)"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("localizer steps 40,"), std::string::npos) << run.err;
  std::size_t steps = 0;
  for (const PoseMessage& m : run.messages) steps += m.stamp_s < kHourStart + 3600.0 ? 1 : 0;
  EXPECT_GE(steps, 40u);  // each step, and the status of cycles after the last repeats its time
}

// configs/robot-velodyne.ini after configs/lidar3d.ini is a live lidar config, and MRPT's
// driver takes its [velodyne] section (its loadConfig, with the comments).
TEST(RobotVelodyne, ExampleConfigLoads) {
  const std::string dir = test::makeTempDir("robot_velodyne_example");
  test::writeFile(dir + "/robot.ini", test::readFile(kLidarIni) + "\n" +
                                          test::readFile(std::string(PM_SOURCE_DIR) + "/configs/robot-velodyne.ini"));
  const RobotConfig c = loadRobotConfig(dir + "/robot.ini");
  EXPECT_EQ(c.loop.source, "live");
  EXPECT_EQ(c.lidar_source.section, "velodyne");
  EXPECT_TRUE(c.localize.lidar.has_value());
  const devices::MrptVelodyne lidar(dir + "/robot.ini", "velodyne");
  EXPECT_EQ(lidar.driver(), "CVelodyneScanner");
  EXPECT_FALSE(lidar.fromPcap());
}

TEST(RobotVelodyne, LiveLidarConfigsAreChecked) {
  const std::string dir = test::makeTempDir("robot_velodyne_cfg");
  test::writeFile(dir + "/map.pmmap", "");
  const std::string base = "[robot]\nmap = map.pmmap\nsource = live\n";
  test::writeFile(dir + "/a.ini", test::readFile(kLidarIni) + "\n" + base);
  try {
    loadRobotConfig(dir + "/a.ini");
    FAIL() << "a live [lidar3d] run without its lidar";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("[lidar_source] section"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/b.ini", base + "[laser_source]\nsection = LASER\n[LASER]\ndriver = CHokuyoURG\n" +
                                      "[lidar_source]\nsection = velodyne\n[velodyne]\ndriver = CVelodyneScanner\n");
  try {
    loadRobotConfig(dir + "/b.ini");
    FAIL() << "a lidar without the [lidar3d] stage";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("[lidar_source] section"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a [lidar3d] stage"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/d.ini", test::readFile(kLidarIni) + "\n" + base +
                                      "[lidar_source]\nsection = velodyne\nsectoin = other\n[velodyne]\n");
  try {
    loadRobotConfig(dir + "/d.ini");
    FAIL() << "an unknown key in [lidar_source]";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("sectoin"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/c.ini", test::readFile(kLidarIni) + "\n" + base +
                                      "[lidar_source]\nsection = velodyne\nreopen_interval_s = 0\n");
  try {
    loadRobotConfig(dir + "/c.ini");
    FAIL() << "reopen_interval_s out of range";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("reopen_interval_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pm::robot
