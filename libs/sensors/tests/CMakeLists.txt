# The sensor-to-points stages.
pm_add_test(sensors_unit_test SOURCES laser_scan_test.cpp DEPS pm::sensors LABELS unit)
