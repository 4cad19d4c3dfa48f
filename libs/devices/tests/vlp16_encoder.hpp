#pragma once
// A VLP-16 packet encoder and pcap writer for the tests (no hardware): a turn of firings
// -> the sensor's 1206-byte data packets (VLP-16 User Manual, "Data Packet Format": 12
// blocks of flag 0xFFEE, azimuth in 0.01 deg, then 2 firings x 16 lasers of distance in
// 2 mm units and reflectivity; a 4-byte timestamp in us since the top of the hour; the
// factory bytes 0x37 strongest return, 0x22 VLP-16), a 512-byte position packet with a
// $GPRMC sentence (so MRPT's driver stamps the turns from the packets' own clock instead
// of the computer's), and a pcap file of them as Ethernet/IPv4/UDP datagrams from
// 192.168.1.201 to ports 2368 (data) and 8308 (position), as Wireshark records them.
// Written from the manual; MRPT's decoder (CObservationVelodyneScan::generatePointCloud)
// is what the tests check it against.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pm::test::vlp16 {

constexpr int kLasers = 16;
constexpr int kBlocks = 12;
constexpr int kFiringsPerPacket = 2 * kBlocks;
constexpr std::size_t kDataBytes = 1206;
constexpr std::size_t kPositionBytes = 512;
constexpr std::uint16_t kDataPort = 2368;
constexpr std::uint16_t kPositionPort = 8308;
constexpr double kDistanceUnit_m = 0.002;

// The manual's laser order: ids 0, 2, ..., 14 at -15, -13, ..., -1 deg and 1, 3, ..., 15
// at 1, 3, ..., 15 deg.
inline double elevationDeg(int laser) { return laser % 2 == 0 ? laser - 15.0 : double(laser); }
// The laser of an elevation (an odd whole number of degrees in [-15, 15]); -1 otherwise.
inline int laserOf(double elevation_deg) {
  const long e = std::lround(elevation_deg);
  if (std::abs(elevation_deg - double(e)) > 0.05 || e % 2 == 0 || e < -15 || e > 15) return -1;
  return e < 0 ? int(e + 15) : int(e);
}

// One firing of the 16 lasers: its time (s after the top of the hour), its azimuth (0.01
// deg, clockwise from the sensor's x axis seen from above) and each laser's range (m; 0:
// no return).
struct Firing {
  double t_s = 0.0;
  int azimuth_cdeg = 0;
  std::array<double, kLasers> range_m{};
};

using Packet = std::vector<std::uint8_t>;

inline void put16(Packet& p, std::size_t at, std::uint16_t v) {
  p[at] = std::uint8_t(v & 0xff);
  p[at + 1] = std::uint8_t(v >> 8);
}
inline void put32(Packet& p, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[at + i] = std::uint8_t((v >> (8 * i)) & 0xff);
}
inline std::uint32_t microsOfHour(double t_s) {
  return std::uint32_t(std::llround(t_s * 1e6) % 3600000000LL);
}

// Firings in groups of 24 (two per block) -> data packets; a last partial group is
// dropped. The packet's timestamp is its first firing's time.
inline std::vector<Packet> encodeData(const std::vector<Firing>& firings) {
  std::vector<Packet> out;
  for (std::size_t f0 = 0; f0 + kFiringsPerPacket <= firings.size(); f0 += kFiringsPerPacket) {
    Packet p(kDataBytes, 0);
    for (int b = 0; b < kBlocks; ++b) {
      const std::size_t at = std::size_t(b) * 100;
      p[at] = 0xff;
      p[at + 1] = 0xee;
      put16(p, at + 2, std::uint16_t(firings[f0 + 2 * b].azimuth_cdeg % 36000));
      for (int half = 0; half < 2; ++half) {
        const Firing& f = firings[f0 + 2 * b + half];
        for (int k = 0; k < kLasers; ++k) {
          const std::size_t r = at + 4 + 3 * std::size_t(half * kLasers + k);
          const double units = std::round(f.range_m[k] / kDistanceUnit_m);
          if (f.range_m[k] <= 0.0 || units > 65535.0) continue;  // no return
          put16(p, r, std::uint16_t(units));
          p[r + 2] = 100;  // reflectivity
        }
      }
    }
    put32(p, 1200, microsOfHour(firings[f0].t_s));
    p[1204] = 0x37;  // strongest return
    p[1205] = 0x22;  // VLP-16
    out.push_back(std::move(p));
  }
  return out;
}

// A position packet whose $GPRMC says the fix is valid ('A') at hh:00:00 of the date.
inline Packet positionPacket(double t_s, int day, int month, int year2, int hour) {
  Packet p(kPositionBytes, 0);
  put32(p, 198, microsOfHour(t_s));
  char body[128];
  std::snprintf(body, sizeof body, "GPRMC,%02d0000.00,A,4807.0380,N,01131.0000,E,000.0,000.0,%02d%02d%02d,,,A",
                hour, day, month, year2);
  std::uint8_t sum = 0;
  for (const char* c = body; *c; ++c) sum ^= std::uint8_t(*c);
  char sentence[160];
  std::snprintf(sentence, sizeof sentence, "$%s*%02X\r\n", body, sum);
  for (std::size_t i = 0; sentence[i]; ++i) p[206 + i] = std::uint8_t(sentence[i]);
  return p;
}

struct Datagram {
  double t_s = 0.0;  // capture time (the pcap record's; MRPT's driver does not use it)
  std::uint16_t port = kDataPort;
  Packet payload;
};

// A pcap file (libpcap format 2.4, Ethernet link type) of the datagrams.
inline void writePcap(const std::string& path, const std::vector<Datagram>& datagrams) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  Packet h(24, 0);
  put32(h, 0, 0xa1b2c3d4u);
  put16(h, 4, 2);
  put16(h, 6, 4);
  put32(h, 16, 65535);
  put32(h, 20, 1);  // LINKTYPE_ETHERNET
  out.write(reinterpret_cast<const char*>(h.data()), std::streamsize(h.size()));
  std::uint16_t id = 0;
  for (const Datagram& d : datagrams) {
    const std::size_t ip_len = 20 + 8 + d.payload.size(), frame = 14 + ip_len;
    Packet r(16 + frame, 0);
    const double sec = std::floor(d.t_s);
    put32(r, 0, std::uint32_t(sec));
    put32(r, 4, std::uint32_t(std::lround((d.t_s - sec) * 1e6)) % 1000000u);
    put32(r, 8, std::uint32_t(frame));
    put32(r, 12, std::uint32_t(frame));
    const std::size_t e = 16;
    for (int i = 0; i < 6; ++i) r[e + i] = 0xff;  // broadcast, as the sensor sends
    const std::uint8_t src_mac[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};
    for (int i = 0; i < 6; ++i) r[e + 6 + i] = src_mac[i];
    r[e + 12] = 0x08;  // IPv4 (big-endian fields from here)
    const std::size_t ip = e + 14;
    const std::uint8_t ip_header[20] = {0x45, 0, std::uint8_t(ip_len >> 8), std::uint8_t(ip_len & 0xff),
                                        std::uint8_t(id >> 8), std::uint8_t(id & 0xff), 0x40, 0, 64, 17, 0, 0,
                                        192, 168, 1, 201, 255, 255, 255, 255};
    ++id;
    for (int i = 0; i < 20; ++i) r[ip + i] = ip_header[i];
    std::uint32_t sum = 0;
    for (int i = 0; i < 20; i += 2) sum += (std::uint32_t(r[ip + i]) << 8) | r[ip + i + 1];
    while (sum >> 16) sum = (sum & 0xffff) + (sum >> 16);
    r[ip + 10] = std::uint8_t((~sum >> 8) & 0xff);
    r[ip + 11] = std::uint8_t(~sum & 0xff);
    const std::size_t udp = ip + 20, udp_len = 8 + d.payload.size();
    const std::uint8_t udp_header[8] = {std::uint8_t(d.port >> 8), std::uint8_t(d.port & 0xff),
                                        std::uint8_t(d.port >> 8), std::uint8_t(d.port & 0xff),
                                        std::uint8_t(udp_len >> 8), std::uint8_t(udp_len & 0xff), 0, 0};
    for (int i = 0; i < 8; ++i) r[udp + i] = udp_header[i];
    std::copy(d.payload.begin(), d.payload.end(), r.begin() + std::ptrdiff_t(udp + 8));
    out.write(reinterpret_cast<const char*>(r.data()), std::streamsize(r.size()));
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace pm::test::vlp16
