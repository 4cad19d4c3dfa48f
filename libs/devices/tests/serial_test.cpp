// A serial line through a pseudo-terminal: lines arrive split, garbage and an endless
// line are handed to the parser as they are (it counts them), errors name the device.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "pm/devices/serial.hpp"

namespace pm::devices {
namespace {

TEST(Serial, LinesThroughAPty) {
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  SerialPort port(name, 115200);
  const std::string text = "PMO1 1 10 0 0 0\nPMO1 2 10.1 0.1 0 0\n\x01\x02zz\n" +
                           std::string(500, 'y') + "\nPMC1 3 10.2 0.5\n";
  ASSERT_EQ(::write(master, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  LineSplitter lines(200);
  std::vector<std::string> got;
  for (int i = 0; i < 100 && got.size() < 5; ++i) {
    lines.feed(port.readAvailable());
    while (auto l = lines.next()) got.push_back(*l);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(got.size(), 5u);
  EXPECT_EQ(got[0], "PMO1 1 10 0 0 0");
  EXPECT_EQ(got[2], "\x01\x02zz");
  EXPECT_EQ(got[3].size(), 201u);
  EXPECT_EQ(got[4], "PMC1 3 10.2 0.5");
  EXPECT_FALSE(port.failed());
  ::close(slave);
  ::close(master);  // the other end goes away, as an unplugged adapter
  port.readAvailable();
  EXPECT_TRUE(port.failed());
}

TEST(Serial, ErrorsNameTheDevice) {
  try {
    SerialPort p("/dev/pm-no-such-tty", 115200);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/pm-no-such-tty"), std::string::npos);
  }
  EXPECT_THROW(SerialPort("/dev/null", 12345), std::runtime_error);  // bad baud
  EXPECT_THROW(SerialPort("/dev/null", 115200), std::runtime_error); // not a tty
}

}  // namespace
}  // namespace pm::devices
