#pragma once
// What the Velodyne tests share: synthetic VLP-16 turns, their datagrams, MRPT's decoder
// on them, a grabber section and a loop taking the driver's sweeps.
#include <chrono>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/VelodyneCalibration.h>

#include "pm/devices/mrpt_velodyne.hpp"
#include "pm_test_util.hpp"
#include "vlp16_encoder.hpp"

namespace pm::devices::velodyne_fixture {

namespace v = test::vlp16;
constexpr int kPerTurn = 1800;             // 0.2 deg a firing at 10 Hz
constexpr double kFiringDt = 0.1 / kPerTurn;
// 2026-01-01 00:00:00 UTC: the hour the position packet's $GPRMC gives the turns.
constexpr double kHourStart = 1767225600.0;

// `turns` synthetic turns (fixed seed): ranges 1.5-60 m, 3 % no return, starting 12.5 s
// after the hour; then the first packet's worth of the next turn, which closes the last.
inline std::vector<v::Firing> turns(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> range(1.5, 60.0), u(0.0, 1.0);
  std::vector<v::Firing> f;
  for (int i = 0; i < n * kPerTurn + v::kFiringsPerPacket; ++i) {
    v::Firing x;
    x.t_s = 12.5 + i * kFiringDt;
    x.azimuth_cdeg = (i % kPerTurn) * 20;
    for (double& r : x.range_m) r = u(rng) < 0.03 ? 0.0 : range(rng);
    f.push_back(x);
  }
  return f;
}

inline std::vector<v::Datagram> datagrams(const std::vector<v::Firing>& firings) {
  std::vector<v::Datagram> d{{12.4, v::kPositionPort, v::positionPacket(12.4, 1, 1, 26, 0)}};
  for (v::Packet& p : v::encodeData(firings)) d.push_back({12.5, v::kDataPort, std::move(p)});
  return d;
}

// MRPT's decoder on packets [first, last) of one turn.
inline mrpt::obs::CObservationVelodyneScan decoded(const std::vector<v::Packet>& packets, std::size_t first,
                                            std::size_t last) {
  mrpt::obs::CObservationVelodyneScan obs;
  obs.calibration = mrpt::obs::VelodyneCalibration::LoadDefaultCalibration("VLP16");
  obs.timestamp = mrpt::Clock::fromDouble(kHourStart + 12.5);
  for (std::size_t i = first; i < last; ++i) {
    mrpt::obs::CObservationVelodyneScan::TVelodyneRawPacket raw;
    std::memcpy(&raw, packets[i].data(), sizeof raw);
    obs.scan_packets.push_back(raw);
  }
  mrpt::obs::CObservationVelodyneScan::TGeneratePointCloudParameters gp;
  gp.generatePerPointTimestamp = true;
  gp.minDistance = 0.0f;
  obs.generatePointCloud(gp);
  return obs;
}

inline std::string ini(const std::string& extra) {
  const std::string path = test::makeTempDir("velodyne") + "/grabber.ini";
  test::writeFile(path, "[velodyne]\ndriver = CVelodyneScanner\nmodel = VLP16\n" + extra);
  return path;
}

// Every sweep the driver gives until it stops (the pcap's end) or `want` came.
inline std::vector<sensors::PointSweep> drain(MrptVelodyne& lidar, std::size_t want, std::string* why) {
  std::vector<sensors::PointSweep> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (got.size() < want && std::chrono::steady_clock::now() < end) {
    try {
      for (sensors::PointSweep& s : lidar.poll()) got.push_back(std::move(s));
    } catch (const std::runtime_error& e) {
      *why = e.what();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return got;
}

}  // namespace pm::devices::velodyne_fixture
