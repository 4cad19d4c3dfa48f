// UDP over loopback: what is sent arrives whole; an oversized datagram is seen as such;
// a bad listen address is an error naming it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pm/devices/udp.hpp"

namespace pm::devices {
namespace {

TEST(Udp, LoopbackRoundTrip) {
  UdpReceiver rx("127.0.0.1", 0);
  ASSERT_NE(rx.port(), 0);
  UdpSender tx("127.0.0.1", rx.port());
  EXPECT_FALSE(rx.receive());
  ASSERT_TRUE(tx.send(std::string("a\0b", 3)));
  const auto got = rx.receiveWait(1000);
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, std::string("a\0b", 3));
  ASSERT_TRUE(tx.send(std::string(500, 'x')));
  const auto big = rx.receiveWait(1000, 200);
  ASSERT_TRUE(big);
  EXPECT_EQ(big->size(), 201u);  // cut to max + 1: the caller sees it is too big
}

TEST(Udp, BadAddressesAreErrors) {
  EXPECT_THROW(UdpReceiver("localhost", 0), std::runtime_error);  // IPv4 literal only
  EXPECT_THROW(UdpSender("1.2.3", 5), std::runtime_error);
  UdpReceiver a("127.0.0.1", 0);
  try {
    UdpReceiver b("127.0.0.1", a.port());
    FAIL() << "the port is taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(a.port())), std::string::npos);
  }
}

}  // namespace
}  // namespace pm::devices
