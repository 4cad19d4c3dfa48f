#include "pm/robot/tool.hpp"

#include <iostream>
#include <stdexcept>
#include <string>

#include "pm/devices/usb.hpp"

namespace pm::robot {
namespace {

constexpr const char* kUsage =
    "usage: pm-robot --config ROBOT.ini [options]\n"
    "       pm-robot --list-devices\n"
    "\n"
    "The on-robot localiser: reads the sensors the config names (or replays a log), runs\n"
    "one Localizer cycle per period and publishes pose, covariance and state over UDP.\n"
    "  --list-devices      USB devices attached, and which config section would use them\n"
    "  --help              this text\n";

}  // namespace

int runRobotTool(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      out << kUsage;
      return 0;
    }
    if (a == "--list-devices") {
      list = true;
    } else {
      err << "pm-robot: unknown option '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  if (list) {
    out << devices::formatDeviceList(devices::listUsbDevices());
    return 0;
  }
  err << "pm-robot: --config is required\n" << kUsage;
  return 2;
}

int runRobotTool(int argc, const char* const* argv) {
  return runRobotTool(argc, argv, std::cout, std::cerr);
}

}  // namespace pm::robot
