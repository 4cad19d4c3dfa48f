# Devices without hardware: the Dynamixel codec against packets computed by hand from the
# protocol 1.0 rules, USB recognition, UDP over loopback, a serial line through a
# pseudo-terminal, the MRPT laser section's loading and error paths, a video file as a
# camera; the tests' VLP-16 encoder against MRPT's decoder and a pcap file of its packets
# through MRPT's CVelodyneScanner.
pm_add_test(devices_unit_test
  SOURCES dynamixel_test.cpp usb_test.cpp udp_test.cpp serial_test.cpp mrpt_laser_test.cpp
          camera_test.cpp mrpt_velodyne_test.cpp
  DEPS pm::devices pm::io pm::mrpt_io mrpt::obs opencv_videoio opencv_imgproc util
  LABELS unit)

# The Velodyne driver's live UDP path on loopback: its ports (2368, 8308) are fixed, so its
# tests hold them alone.
pm_add_test(devices_velodyne_udp_test
  SOURCES mrpt_velodyne_udp_test.cpp
  DEPS pm::devices pm::io pm::mrpt_io mrpt::obs util
  LABELS unit
  RESOURCE_LOCK velodyne_udp)
