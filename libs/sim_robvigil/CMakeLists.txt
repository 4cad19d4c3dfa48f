# RobVigil simulator: OctoMap building, tilting + planar laser or a 3D lidar, odometry, compass, people.
# OctoMap and MRPT stay private (the public header is plain C++ and Eigen).
find_package(MRPT 2.5 REQUIRED COMPONENTS obs io poses serialization maps)
find_package(octomap REQUIRED)
pm_add_library(sim_robvigil
  SOURCES src/simulate.cpp src/tool.cpp
  PUBLIC_DEPS pm::common pm::sensors
  PRIVATE_DEPS pm::io pm::cli pm::rosbag mrpt::obs mrpt::maps mrpt::io mrpt::poses mrpt::serialization ${OCTOMAP_LIBRARIES})
target_include_directories(pm_sim_robvigil SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
