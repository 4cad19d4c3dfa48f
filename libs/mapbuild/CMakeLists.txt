# Map sources -> occupancy grid -> field, and the pm-map-build tool as a library
# function (CONVENTIONS §2). MRPT, OpenCV and OctoMap stay private to this library; the
# preview is drawn by pm::plot, OpenCV here only reads map images; MRPT's yaml reads ROS
# map yamls.
find_package(MRPT 2.5 REQUIRED COMPONENTS maps obs io serialization containers)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
find_package(octomap REQUIRED)
pm_add_library(mapbuild
  SOURCES
    src/build.cpp
    src/image_grid.cpp
    src/msl_field.cpp
    src/octomap_source.cpp
    src/octree_stream.cpp
    src/mrpt_source.cpp
    src/preview.cpp
    src/ros_export.cpp
    src/scan_grid.cpp
    src/tool.cpp
  PUBLIC_DEPS pm::mapfile pm::field pm::io pm::common
  PRIVATE_DEPS pm::cli pm::carmen pm::plot pm::mrpt_io mrpt::maps mrpt::obs mrpt::io mrpt::serialization
               mrpt::containers
               opencv_core opencv_imgcodecs ${OCTOMAP_LIBRARIES})
target_include_directories(pm_mapbuild SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
