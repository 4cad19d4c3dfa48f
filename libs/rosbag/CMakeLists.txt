# ROS 1 and ROS 2 bags -> replay events (pm/replay/event.hpp), read in a stream (no ROS
# installation needed).
find_package(PkgConfig REQUIRED)
find_package(BZip2 REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(PM_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(PM_LZ4 REQUIRED IMPORTED_TARGET liblz4)
pm_add_library(rosbag
  SOURCES
    src/bag.cpp
    src/compression.cpp
    src/mcap.cpp
    src/ros1.cpp
    src/sqlite.cpp
    src/messages.cpp
    src/rosbag.cpp
    src/tf_tree.cpp
    src/ros1_writer.cpp
  PUBLIC_DEPS pm::common pm::sensors pm::replay_event Eigen3::Eigen
  PRIVATE_DEPS pm::io BZip2::BZip2 SQLite::SQLite3 PkgConfig::PM_ZSTD PkgConfig::PM_LZ4)
# The test bags (scripts/make-test-bags.py), for this library's tests and pm-localize's.
set(PM_TEST_BAGS ${PROJECT_BINARY_DIR}/test-bags CACHE INTERNAL "ROS bags written for the tests")
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
