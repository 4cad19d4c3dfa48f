# Devices without hardware: the Dynamixel codec against packets computed by hand from the
# protocol 1.0 rules, USB recognition, UDP over loopback, a serial line through a
# pseudo-terminal, the MRPT laser section's loading and error paths, a video file as a
# camera.
pm_add_test(devices_unit_test
  SOURCES dynamixel_test.cpp usb_test.cpp udp_test.cpp serial_test.cpp mrpt_laser_test.cpp
          camera_test.cpp
  DEPS pm::devices pm::io opencv_videoio opencv_imgproc util
  LABELS unit)
