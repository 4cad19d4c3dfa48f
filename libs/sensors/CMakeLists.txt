# Sensor-to-points stages (METHOD §5). Eigen only; readers convert into these structs.
pm_add_library(sensors
  SOURCES src/laser_scan.cpp src/tilting_laser.cpp src/lidar3d.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
