// The 3D lidar through MRPT's own CVelodyneScanner, without a lidar: VLP-16 packets made by
// the tests' encoder (vlp16_encoder.hpp, written from the user manual) are decoded by
// MRPT's generatePointCloud (the oracle for the encoder: the returns come back within
// the encoding's 2 mm and 0.01 deg), then played through the real driver from a pcap file
// (pcap_input) and, in the VelodyneUdp tests, sent to its UDP port on loopback.
#include <gtest/gtest.h>

#include <cmath>

#include <mrpt/obs/CObservationVelodyneScan.h>

#include "pm/devices/mrpt_velodyne.hpp"
#include "pm/io/error.hpp"
#include "pm/mrpt_io/mrpt_convert.hpp"
#include "pm_test_util.hpp"
#include "velodyne_fixture.hpp"

namespace pm::devices {
namespace {

using namespace velodyne_fixture;

// The encoder against MRPT's decoder: every return of the first turn that MRPT reads comes
// back, in packet order, at its range within 2 mm (the distance unit, rounded: 1 mm), on
// its laser's elevation, at its azimuth within 0.01 deg (the azimuth unit), and at its
// packet's time.
// - MRPT 2.5's generatePointCloud reads the first 16 of a VLP-16 block's 32 returns only
//   (its loop runs over one firing), so the second firing of each block is not decoded: a
//   turn gives the returns of every other firing, 0.4 deg apart.
// - The azimuth of laser k is the block's plus the turn during the laser timing (the
//   manual fires laser k 2.304 us after laser 0; the block's 0.4 deg takes 110.592 us),
//   which MRPT adds in whole 0.01 deg units: up to 0.13 deg for laser 15. The encoder
//   writes the firing's azimuth, as the sensor does; the simulator fires all 16 lasers at
//   once, so its returns come back turned by this much.
// - MRPT's sine/cosine table spreads 36000 azimuth units over 35999 steps, so a point at
//   azimuth a lies up to a/360 x 0.01 deg further on: within the 0.01 deg bound.
TEST(Vlp16Encoder, MrptDecodesTheEncodedReturnsWithinTheEncodingResolution) {
  const std::vector<v::Firing> f = turns(1);
  const std::vector<v::Packet> packets = v::encodeData(f);
  ASSERT_EQ(packets.size(), std::size_t(kPerTurn / v::kFiringsPerPacket + 1));
  ASSERT_EQ(packets[0].size(), v::kDataBytes);
  const mrpt::obs::CObservationVelodyneScan obs = decoded(packets, 0, kPerTurn / v::kFiringsPerPacket);
  const auto& pc = obs.point_cloud;
  std::size_t n = 0;
  double worst_range = 0, worst_az = 0, worst_el = 0, worst_t = 0;
  for (int i = 0; i < kPerTurn; i += 2) {  // the first firing of each block
    for (int k = 0; k < v::kLasers; ++k) {
      const double r = f[i].range_m[k];
      if (r <= 0.0 || r < obs.minRange) continue;  // none sent; MRPT drops < minRange (1 m)
      ASSERT_LT(n, pc.size());
      const double x = pc.x[n], y = pc.y[n], z = pc.z[n];
      const double range = std::sqrt(x * x + y * y + z * z);
      const double az = std::atan2(-y, x) * 180.0 / kPi;
      // 40 units x (k x 2.304) / 110.592 = 5k/6 units, rounded half up as MRPT rounds.
      const int timing_cdeg = (5 * k + 3) / 6;
      const double want_az = (f[i].azimuth_cdeg + timing_cdeg) / 100.0;
      worst_range = std::max(worst_range, std::abs(range - r));
      worst_az = std::max(worst_az, std::abs(std::remainder(az - want_az, 360.0)));
      worst_el = std::max(worst_el, std::abs(std::asin(z / range) * 180.0 / kPi - v::elevationDeg(k)));
      const double t = mrpt::Clock::toDouble(pc.timestamp[n]) - kHourStart;
      worst_t = std::max(worst_t, std::abs(t - f[i - i % v::kFiringsPerPacket].t_s));
      ++n;
    }
  }
  EXPECT_EQ(n, pc.size());
  EXPECT_LE(worst_range, 0.001 + 1e-5);  // float32 points at up to 60 m: 4 um
  EXPECT_LE(worst_az, 0.01 + 1e-4);  // float32 coordinates
  EXPECT_LE(worst_el, 0.01);
  EXPECT_LE(worst_t, 2e-6);  // the packet clock's 1 us, and a double's 0.24 us at 1.8e9 s
  RecordProperty("points", int(n));
  std::printf("decoded %zu returns: range %.2e m, azimuth %.4f deg, elevation %.4f deg, time %.1e s\n", n,
              worst_range, worst_az, worst_el, worst_t);
}

// The same packets from a pcap file through MRPT's CVelodyneScanner: the turns MRPT's
// decoder makes of the packets, through mrpt_io::toPointSweep, stamped by the position
// packet's $GPRMC hour and the packets' microseconds, restamped at their last point.
TEST(MrptVelodyne, PcapPlaybackGivesTheDecodedTurns) {
  const std::vector<v::Firing> f = turns(2);
  const std::string dir = test::makeTempDir("velodyne-pcap");
  v::writePcap(dir + "/run.pcap", datagrams(f));
  MrptVelodyne lidar(ini("pcap_input = " + dir + "/run.pcap\npcap_read_once = true\npcap_read_fast = true\n"),
                     "velodyne");
  EXPECT_TRUE(lidar.fromPcap());
  EXPECT_FALSE(lidar.isOpen());
  lidar.open();
  std::string why;
  const std::vector<sensors::PointSweep> got = drain(lidar, 3, &why);
  ASSERT_EQ(got.size(), 2u) << why;
  EXPECT_NE(why.find("[velodyne] CVelodyneScanner stopped: the end of pcap_input"), std::string::npos) << why;
  EXPECT_FALSE(lidar.isOpen());
  const std::vector<v::Packet> packets = v::encodeData(f);
  const std::size_t per_turn = kPerTurn / v::kFiringsPerPacket;
  for (std::size_t s = 0; s < 2; ++s) {
    mrpt::obs::CObservationVelodyneScan obs = decoded(packets, s * per_turn, (s + 1) * per_turn);
    obs.timestamp = mrpt::Clock::fromDouble(kHourStart + f[s * kPerTurn].t_s);
    const sensors::PointSweep want = stampAtLastPoint(mrpt_io::toPointSweep(obs));
    const double last_packet_t = f[s * kPerTurn + (per_turn - 1) * v::kFiringsPerPacket].t_s;
    EXPECT_NEAR(got[s].t, kHourStart + last_packet_t, 1e-5) << "sweep " << s;
    ASSERT_EQ(got[s].points.cols(), want.points.cols());
    EXPECT_LE((got[s].points - want.points).cwiseAbs().maxCoeff(), 1e-6);
    ASSERT_EQ(got[s].dt_s.size(), want.dt_s.size());
    EXPECT_NEAR(got[s].dt_s.front(), -(last_packet_t - f[s * kPerTurn].t_s), 1e-5);
    EXPECT_EQ(got[s].dt_s.back(), 0.0f);
  }
}

TEST(MrptVelodyne, SectionErrorsAreNamed) {
  try {
    MrptVelodyne lidar(ini("pcap_input = /nonexistent/run.pcap\n"), "velodyne");
    FAIL() << "a pcap_input that does not exist";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("[velodyne] pcap_input"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run.pcap"), std::string::npos) << e.what();
  }
  const std::string path = test::makeTempDir("velodyne-bad") + "/grabber.ini";
  test::writeFile(path, "[velodyne]\ndriver = CHokuyoURG\n");
  try {
    MrptVelodyne lidar(path, "velodyne");
    FAIL() << "not a lidar driver";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'CHokuyoURG' is not supported; one of CVelodyneScanner"),
              std::string::npos)
        << e.what();
  }
  test::writeFile(path, "[velodyne]\ndriver = CVelodyneScanner\nmodel = VLP99\n");
  try {
    MrptVelodyne lidar(path, "velodyne");
    FAIL() << "no such model";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("CVelodyneScanner rejects the section"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MrptVelodyne(path, "no_such_section"), io::ConfigError);
}

TEST(MrptVelodyne, StampAtLastPointShiftsTheTimes) {
  sensors::PointSweep s;
  s.t = 10.0;
  s.points = PointCloud::Zero(3, 3);
  s.dt_s = {0.0f, 0.05f, 0.02f};
  const sensors::PointSweep r = stampAtLastPoint(s);
  EXPECT_NEAR(r.t, 10.05, 1e-7);
  EXPECT_NEAR(r.dt_s[0], -0.05f, 1e-7);
  EXPECT_EQ(r.dt_s[1], 0.0f);
  EXPECT_NEAR(r.dt_s[2], -0.03f, 1e-7);
  s.dt_s.clear();
  EXPECT_EQ(stampAtLastPoint(s).t, 10.0);
}

}  // namespace
}  // namespace pm::devices
