# ROS 1 and ROS 2 bags -> plain odometry/scan/compass events (no ROS installation needed).
find_package(PkgConfig REQUIRED)
find_package(BZip2 REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(PM_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(PM_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pm_add_library(rosbag
  SOURCES
    src/bag.cpp
    src/messages.cpp
    src/rosbag.cpp
  PUBLIC_DEPS pm::common pm::sensors Eigen3::Eigen
  PRIVATE_DEPS pm::io BZip2::BZip2 SQLite::SQLite3 PkgConfig::PM_ZSTD PkgConfig::PM_LZ4)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
