# The sensor-to-points stages; the tilting laser's chain against MRPT's CPose3D.
find_package(MRPT 2.5 REQUIRED COMPONENTS poses)
pm_add_test(sensors_unit_test SOURCES laser_scan_test.cpp lidar3d_test.cpp DEPS pm::sensors LABELS unit)
pm_add_test(sensors_oracle_test SOURCES tilting_laser_test.cpp DEPS pm::sensors mrpt::poses
            LABELS oracle)
