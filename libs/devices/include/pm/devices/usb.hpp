#pragma once
// USB devices pm-robot knows (libusb-1.0): enumeration at start, hot-plug watching while
// running, and the recognition of the sensors by vendor/product (and, for cameras, by
// the USB video class). The recognition is a pure function; the rest talks to libusb.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pm::devices {

enum class UsbKind { kUnknown, kHokuyoUrg, kFtdiSerial, kCp210xSerial, kUvcCamera };
const char* toString(UsbKind k);
// The pm-robot config section that would use a device of this kind ("" for none).
const char* configSectionFor(UsbKind k);

// Hokuyo URG (15d1:0000, USB CDC-ACM), FTDI serial adapters (0403:6001 FT232R, 6010
// FT2232, 6011 FT4232, 6014 FT232H, 6015 FT-X: USB2Dynamixel, U2D2 and most odometry
// boards), Silicon Labs CP210x (10c4:ea60, ea70, ea71), and any device with a USB video
// class interface (class 0x0e) as a UVC camera.
UsbKind classifyUsb(std::uint16_t vendor, std::uint16_t product, bool has_video_interface);

struct UsbDevice {
  std::uint16_t vendor = 0, product = 0;
  int bus = 0, address = 0;
  std::string port_path;  // "1-2.3" style, as in /sys/bus/usb/devices
  UsbKind kind = UsbKind::kUnknown;
};
// "bus 1 port 1-2 15d1:0000 Hokuyo URG laser -> the laser section (driver = CHokuyoURG)";
// `section` (when not empty) replaces the generic section name, e.g. with the one a
// loaded config actually has.
std::string describe(const UsbDevice& d, const std::string& section = "");

struct UsbScan {
  bool available = false;  // libusb could be initialised
  std::string error;       // why not, when !available
  std::vector<UsbDevice> devices;
};
UsbScan listUsbDevices();

// The text of `pm-robot --list-devices`: every device, recognised ones with the section
// that would use them; "no USB device found" or the reason USB is unavailable.
// `sections(kind)`, when given, names the config's own section for a kind ("" = generic).
std::string formatDeviceList(const UsbScan& scan,
                             const std::function<std::string(UsbKind)>& sections = {});

// Hot-plug watching through libusb's hotplug callbacks; poll() from the loop (never
// blocks) and get the arrivals and departures of recognised devices since the last call.
class UsbWatcher {
 public:
  struct Event {
    bool arrived = false;  // false: left
    UsbDevice device;
  };
  UsbWatcher();
  ~UsbWatcher();
  UsbWatcher(const UsbWatcher&) = delete;
  UsbWatcher& operator=(const UsbWatcher&) = delete;
  bool active() const;        // false when libusb or its hotplug support is missing
  const std::string& error() const;
  std::vector<Event> poll();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pm::devices
