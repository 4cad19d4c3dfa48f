// The live path of MRPT's CVelodyneScanner without a lidar: the tests' VLP-16 datagrams
// sent to the driver's fixed UDP ports on loopback (ctest RESOURCE_LOCK velodyne_udp: the
// ports are the machine's).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "pm/mrpt_io/mrpt_convert.hpp"
#include "velodyne_fixture.hpp"

namespace pm::devices {
namespace {

using namespace velodyne_fixture;

// The live path: the same datagrams sent to the driver's fixed ports (2368 data, 8308
// position) on loopback, paced so the socket buffers hold them. RESOURCE_LOCK velodyne_udp.
TEST(VelodyneUdp, LiveSocketGivesTheSameTurnsAsThePcap) {
  const std::vector<v::Firing> f = turns(2);
  MrptVelodyne lidar(ini(""), "velodyne");
  EXPECT_FALSE(lidar.fromPcap());
  lidar.open();
  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(sock, 0);
  std::size_t sent = 0;
  for (const v::Datagram& d : datagrams(f)) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(d.port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::sendto(sock, d.payload.data(), d.payload.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
              ssize_t(d.payload.size()));
    // 5 datagrams per 15 ms, a third of what the driver reads (~1 a ms): the socket buffer
    // (~90 datagrams) covers 0.25 s of the worker not running on a loaded machine.
    if (++sent % 5 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  ::close(sock);
  std::string why;
  const std::vector<sensors::PointSweep> got = drain(lidar, 2, &why);
  ASSERT_EQ(got.size(), 2u) << why;
  EXPECT_TRUE(lidar.isOpen());
  const std::vector<v::Packet> packets = v::encodeData(f);
  const std::size_t per_turn = kPerTurn / v::kFiringsPerPacket;
  for (std::size_t s = 0; s < 2; ++s) {
    mrpt::obs::CObservationVelodyneScan obs = decoded(packets, s * per_turn, (s + 1) * per_turn);
    const sensors::PointSweep want = mrpt_io::toPointSweep(obs);
    const double last_packet_t = f[s * kPerTurn + (per_turn - 1) * v::kFiringsPerPacket].t_s;
    EXPECT_NEAR(got[s].t, kHourStart + last_packet_t, 1e-5) << "sweep " << s;
    ASSERT_EQ(got[s].points.cols(), want.points.cols());
    EXPECT_LE((got[s].points - want.points).cwiseAbs().maxCoeff(), 1e-6);
  }
  EXPECT_EQ(lidar.dropped(), 0u);
}

// Another program holding the data port: open() fails naming the section and the driver,
// and the lidar stays closed (pm-robot retries every reopen_interval_s).
TEST(VelodyneUdp, PortInUseIsNamed) {
  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(sock, 0);
  sockaddr_in at{};
  at.sin_family = AF_INET;
  at.sin_port = htons(v::kDataPort);
  at.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  MrptVelodyne lidar(ini(""), "velodyne");
  try {
    lidar.open();
    FAIL() << "port 2368 is taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("[velodyne] CVelodyneScanner cannot start"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(lidar.isOpen());
  ::close(sock);
  lidar.open();  // free again
  EXPECT_TRUE(lidar.isOpen());
}

}  // namespace
}  // namespace pm::devices
