// USB recognition by vendor/product, and enumeration on whatever this machine has (often
// nothing: the message must say so, not crash).
#include <gtest/gtest.h>

#include "pm/devices/usb.hpp"

namespace pm::devices {
namespace {

TEST(Usb, RecognisesTheKnownSensors) {
  EXPECT_EQ(classifyUsb(0x15d1, 0x0000, false), UsbKind::kHokuyoUrg);
  EXPECT_EQ(classifyUsb(0x0403, 0x6001, false), UsbKind::kFtdiSerial);
  EXPECT_EQ(classifyUsb(0x0403, 0x6014, false), UsbKind::kFtdiSerial);
  EXPECT_EQ(classifyUsb(0x10c4, 0xea60, false), UsbKind::kCp210xSerial);
  EXPECT_EQ(classifyUsb(0x046d, 0x0825, true), UsbKind::kUvcCamera);  // a webcam
  EXPECT_EQ(classifyUsb(0x046d, 0xc52b, false), UsbKind::kUnknown);   // a receiver, no video
  EXPECT_EQ(classifyUsb(0x0403, 0x1234, false), UsbKind::kUnknown);
}

TEST(Usb, DescriptionNamesTheSection) {
  UsbDevice d;
  d.vendor = 0x15d1;
  d.bus = 1;
  d.port_path = "1-2";
  d.kind = UsbKind::kHokuyoUrg;
  EXPECT_EQ(describe(d), "bus 1 port 1-2 15d1:0000 Hokuyo URG laser -> the laser section (driver = CHokuyoURG)");
}

TEST(Usb, ListNamesTheConfigsSection) {
  UsbScan scan;
  scan.available = true;
  UsbDevice urg;
  urg.vendor = 0x15d1;
  urg.bus = 1;
  urg.port_path = "1-1";
  urg.kind = UsbKind::kHokuyoUrg;
  UsbDevice mouse = urg;
  mouse.vendor = 0x046d;
  mouse.product = 0xc077;
  mouse.kind = UsbKind::kUnknown;
  scan.devices = {urg, mouse};
  EXPECT_EQ(formatDeviceList(scan, [](UsbKind k) { return k == UsbKind::kHokuyoUrg ? "[LASER]" : "?"; }),
            "USB: 2 device(s), 1 recognised\n"
            "  bus 1 port 1-1 15d1:0000 Hokuyo URG laser -> [LASER]\n"
            "  bus 1 port 1-1 046d:c077 unrecognised\n");
}

TEST(Usb, NoDeviceIsAClearMessage) {
  UsbScan none;
  none.available = true;
  EXPECT_EQ(formatDeviceList(none), "USB: no USB device found (no laser, serial adapter or camera attached)\n");
  UsbScan broken;
  broken.error = "libusb cannot start: x";
  EXPECT_EQ(formatDeviceList(broken), "USB: libusb cannot start: x\n");
}

TEST(Usb, EnumerationOnThisMachineDoesNotFail) {
  const UsbScan scan = listUsbDevices();
  const std::string text = formatDeviceList(scan);
  EXPECT_EQ(text.rfind("USB: ", 0), 0u) << text;
  EXPECT_EQ(scan.available, scan.error.empty());
  UsbWatcher w;  // hot-plug may be unavailable here; poll must still be safe
  EXPECT_TRUE(w.poll().empty() || w.active());
}

}  // namespace
}  // namespace pm::devices
