# Sensor sources and hardware for pm-robot: UDP and serial transports, USB enumeration
# and hot-plug (libusb-1.0), the Dynamixel AX-12 codec, MRPT's laser drivers, OpenCV
# cameras. The protocol codecs are pure; the rest talks to devices.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_package(MRPT 2.5 REQUIRED COMPONENTS hwdrivers obs config)
find_package(OpenCV REQUIRED COMPONENTS core videoio)
pm_add_library(devices
  SOURCES src/udp.cpp src/usb.cpp src/dynamixel.cpp src/serial.cpp src/mrpt_sensors.cpp
          src/camera.cpp
  PUBLIC_DEPS pm::common pm::sensors opencv_core
  PRIVATE_DEPS pm::io pm::mrpt_io PkgConfig::LIBUSB mrpt::hwdrivers mrpt::obs mrpt::config
               opencv_videoio Threads::Threads)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
