#include "pm/devices/usb.hpp"

#include <libusb-1.0/libusb.h>

#include <cstdio>
#include <sstream>

namespace pm::devices {
namespace {

bool hasVideoInterface(libusb_device* dev) {
  libusb_config_descriptor* cfg = nullptr;
  if (libusb_get_config_descriptor(dev, 0, &cfg) != 0 || !cfg) return false;
  bool video = false;
  for (int i = 0; i < cfg->bNumInterfaces && !video; ++i) {
    const libusb_interface& itf = cfg->interface[i];
    for (int a = 0; a < itf.num_altsetting; ++a) {
      if (itf.altsetting[a].bInterfaceClass == LIBUSB_CLASS_VIDEO) video = true;
    }
  }
  libusb_free_config_descriptor(cfg);
  return video;
}

bool describeDevice(libusb_device* dev, UsbDevice* out) {
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(dev, &d) != 0) return false;
  out->vendor = d.idVendor;
  out->product = d.idProduct;
  out->bus = libusb_get_bus_number(dev);
  out->address = libusb_get_device_address(dev);
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(dev, ports, 8);
  std::string path = std::to_string(out->bus);
  for (int i = 0; i < n; ++i) path += (i == 0 ? "-" : ".") + std::to_string(ports[i]);
  out->port_path = path;
  out->kind = classifyUsb(d.idVendor, d.idProduct,
                          d.bDeviceClass == LIBUSB_CLASS_VIDEO || hasVideoInterface(dev));
  return true;
}

}  // namespace

const char* toString(UsbKind k) {
  switch (k) {
    case UsbKind::kUnknown: return "unrecognised";
    case UsbKind::kHokuyoUrg: return "Hokuyo URG laser";
    case UsbKind::kFtdiSerial: return "FTDI USB-serial adapter";
    case UsbKind::kCp210xSerial: return "CP210x USB-serial adapter";
    case UsbKind::kUvcCamera: return "UVC camera";
  }
  return "?";
}

const char* configSectionFor(UsbKind k) {
  switch (k) {
    case UsbKind::kHokuyoUrg: return "the laser section (driver = CHokuyoURG)";
    case UsbKind::kFtdiSerial:
    case UsbKind::kCp210xSerial: return "[dynamixel] or [odometry_serial]";
    case UsbKind::kUvcCamera: return "[camera]";
    case UsbKind::kUnknown: break;
  }
  return "";
}

UsbKind classifyUsb(std::uint16_t vendor, std::uint16_t product, bool has_video_interface) {
  if (vendor == 0x15d1 && product == 0x0000) return UsbKind::kHokuyoUrg;
  if (vendor == 0x0403 && (product == 0x6001 || product == 0x6010 || product == 0x6011 ||
                           product == 0x6014 || product == 0x6015)) {
    return UsbKind::kFtdiSerial;
  }
  if (vendor == 0x10c4 && (product == 0xea60 || product == 0xea70 || product == 0xea71)) {
    return UsbKind::kCp210xSerial;
  }
  if (has_video_interface) return UsbKind::kUvcCamera;
  return UsbKind::kUnknown;
}

std::string describe(const UsbDevice& d, const std::string& config_section) {
  char id[16];
  std::snprintf(id, sizeof id, "%04x:%04x", d.vendor, d.product);
  std::string s = "bus " + std::to_string(d.bus) + " port " + d.port_path + " " + id + " " +
                  toString(d.kind);
  const std::string section = config_section.empty() ? configSectionFor(d.kind) : config_section;
  if (!section.empty()) s += " -> " + section;
  return s;
}

UsbScan listUsbDevices() {
  UsbScan scan;
  libusb_context* ctx = nullptr;
  const int rc = libusb_init(&ctx);
  if (rc != 0) {
    scan.error = std::string("libusb cannot start: ") + libusb_strerror(static_cast<libusb_error>(rc)) +
                 " (no USB bus visible to this process?)";
    return scan;
  }
  scan.available = true;
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  if (n < 0) {
    scan.available = false;
    scan.error = std::string("libusb cannot list devices: ") +
                 libusb_strerror(static_cast<libusb_error>(n));
  }
  for (ssize_t i = 0; i < n; ++i) {
    UsbDevice d;
    if (describeDevice(list[i], &d)) scan.devices.push_back(d);
  }
  if (list) libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return scan;
}

std::string formatDeviceList(const UsbScan& scan,
                             const std::function<std::string(UsbKind)>& sections) {
  std::ostringstream o;
  if (!scan.available) {
    o << "USB: " << scan.error << "\n";
    return o.str();
  }
  if (scan.devices.empty()) {
    o << "USB: no USB device found (no laser, serial adapter or camera attached)\n";
    return o.str();
  }
  std::size_t known = 0;
  for (const UsbDevice& d : scan.devices) known += d.kind != UsbKind::kUnknown;
  o << "USB: " << scan.devices.size() << " device(s), " << known << " recognised\n";
  for (const UsbDevice& d : scan.devices) {
    o << "  " << describe(d, sections && d.kind != UsbKind::kUnknown ? sections(d.kind) : "") << "\n";
  }
  if (known == 0) o << "  none of them is a sensor pm-robot knows\n";
  return o.str();
}

struct UsbWatcher::Impl {
  libusb_context* ctx = nullptr;
  libusb_hotplug_callback_handle handle = 0;
  bool active = false;
  std::string error;
  std::vector<Event> pending;

  static int LIBUSB_CALL onHotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event ev,
                                   void* self) {
    Event e;
    e.arrived = ev == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED;
    // A departed device's descriptor is still cached by libusb; its config may not be.
    if (describeDevice(dev, &e.device) && e.device.kind != UsbKind::kUnknown) {
      static_cast<Impl*>(self)->pending.push_back(e);
    }
    return 0;  // keep the callback
  }
};

UsbWatcher::UsbWatcher() : impl_(std::make_unique<Impl>()) {
  if (libusb_init(&impl_->ctx) != 0) {
    impl_->ctx = nullptr;
    impl_->error = "libusb cannot start: no hot-plug watching";
    return;
  }
  if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
    impl_->error = "this libusb has no hot-plug support";
    return;
  }
  const int rc = libusb_hotplug_register_callback(
      impl_->ctx,
      static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                        LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
      static_cast<libusb_hotplug_flag>(0), LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
      LIBUSB_HOTPLUG_MATCH_ANY, &Impl::onHotplug, impl_.get(), &impl_->handle);
  if (rc != 0) {
    impl_->error = std::string("libusb hot-plug registration failed: ") +
                   libusb_strerror(static_cast<libusb_error>(rc));
    return;
  }
  impl_->active = true;
}

UsbWatcher::~UsbWatcher() {
  if (impl_->ctx) {
    if (impl_->active) libusb_hotplug_deregister_callback(impl_->ctx, impl_->handle);
    libusb_exit(impl_->ctx);
  }
}

bool UsbWatcher::active() const { return impl_->active; }
const std::string& UsbWatcher::error() const { return impl_->error; }

std::vector<UsbWatcher::Event> UsbWatcher::poll() {
  if (impl_->active) {
    timeval zero{0, 0};
    libusb_handle_events_timeout_completed(impl_->ctx, &zero, nullptr);
  }
  std::vector<Event> out;
  out.swap(impl_->pending);
  return out;
}

}  // namespace pm::devices
