// The laser section as MRPT's rawlog-grabber reads it. Without a laser attached only the
// config loading and the error paths can be tested: a good section loads through the
// driver's own loadConfig, a missing device is an error naming the section.
#include <gtest/gtest.h>

#include <stdexcept>

#include "pm/devices/mrpt_imu.hpp"
#include "pm/devices/mrpt_laser.hpp"
#include "pm/io/error.hpp"
#include "pm_test_util.hpp"

namespace pm::devices {
namespace {

std::string writeIni(const std::string& body) {
  const std::string path = test::makeTempDir("laser") + "/grabber.ini";
  test::writeFile(path, body);
  return path;
}

TEST(MrptLaser, GrabberSectionLoadsAndMissingDeviceIsNamed) {
  const std::string ini = writeIni(
      "[LASER]\n"
      "driver = CHokuyoURG\n"
      "process_rate = 90\n"
      "sensorLabel = HOKUYO1\n"
      "COM_port_LIN = /dev/pm-no-such-laser\n"
      "pose_x = 0.1\n");
  MrptLaser laser(ini, "LASER");
  EXPECT_EQ(laser.driver(), "CHokuyoURG");
  EXPECT_FALSE(laser.isOpen());
  EXPECT_TRUE(laser.poll().empty());  // closed: nothing, no throw
  try {
    laser.open();
    FAIL() << "no laser is attached";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("[LASER] CHokuyoURG cannot start"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(laser.isOpen());
}

TEST(MrptLaser, SickDriversLoad) {
  const std::string ini = writeIni(
      "[SICK]\ndriver = CSickLaserSerial\nprocess_rate = 10\nCOM_port_LIN = /dev/pm-no-such\n"
      "[LMS]\ndriver = CLMS100Eth\nprocess_rate = 10\nip_address = 127.0.0.1\nTCP_port = 1\n");
  EXPECT_EQ(MrptLaser(ini, "SICK").driver(), "CSickLaserSerial");
  EXPECT_EQ(MrptLaser(ini, "LMS").driver(), "CLMS100Eth");
}

TEST(MrptLaser, ConfigErrorsNameFileAndSection) {
  const std::string ini = writeIni("[A]\nprocess_rate = 10\n[B]\ndriver = CKinect\n");
  std::string msg = test::thrownMessage<io::ConfigError>([&] { MrptLaser(ini, "LASER"); });
  EXPECT_NE(msg.find(ini + ":[LASER]: no such section"), std::string::npos) << msg;
  msg = test::thrownMessage<io::ConfigError>([&] { MrptLaser(ini, "A"); });
  EXPECT_NE(msg.find("[A] driver: missing; one of CHokuyoURG, CSickLaserSerial, CLMS100Eth"),
            std::string::npos) << msg;
  msg = test::thrownMessage<io::ConfigError>([&] { MrptLaser(ini, "B"); });
  EXPECT_NE(msg.find("'CKinect' is not supported"), std::string::npos) << msg;
  msg = test::thrownMessage<io::ConfigError>([&] { MrptLaser(ini + ".missing", "A"); });
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

}  // namespace
}  // namespace pm::devices

namespace pm::devices {
namespace {

// The compass through MRPT's IMU drivers: the same section rules; no IMU is attached.
TEST(MrptImu, GrabberSectionLoadsAndOtherDriversAreRejected) {
  const std::string ini = writeIni(
      "[IMU]\ndriver = CIMUXSens_MT4\nprocess_rate = 50\nsensorLabel = XSENS\n"
      "portname_LIN = /dev/pm-no-such-imu\n"
      "[GPS]\ndriver = CGPSInterface\nprocess_rate = 10\n");
  MrptImu imu(ini, "IMU");
  EXPECT_EQ(imu.driver(), "CIMUXSens_MT4");
  EXPECT_TRUE(imu.poll().empty());
  EXPECT_FALSE(imu.isOpen());
  // Not opened here: opened without a device, Debian's MRPT 2.5 CIMUXSens_MT4 never
  // returned (the test spun at full CPU until killed), so only the config and error paths
  // are tested.
  const std::string msg = test::thrownMessage<io::ConfigError>([&] { MrptImu(ini, "GPS"); });
  EXPECT_NE(msg.find("'CGPSInterface' is not supported; one of CIMUXSens_MT4, CIMUIntersense"),
            std::string::npos) << msg;
}

}  // namespace
}  // namespace pm::devices
