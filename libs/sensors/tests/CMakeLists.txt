# The sensor-to-points stages.
pm_add_test(sensors_unit_test SOURCES laser_scan_test.cpp DEPS pm::sensors LABELS unit)

find_package(MRPT 2.5 REQUIRED COMPONENTS poses)
pm_add_test(sensors_tilting_laser_test
  SOURCES tilting_laser_test.cpp
  DEPS pm::sensors mrpt::poses
  LABELS oracle)
