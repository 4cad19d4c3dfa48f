# The pm-localize tool as a library function (CONVENTIONS §2): command line, then the
# named steps load inputs -> replay loop -> evaluate -> write outputs, over pm::config,
# pm::replay, pm::localize and pm::evaluation; --report's pictures (report.hpp) drawn by
# pm::plot.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
pm_add_library(localize_tool
  SOURCES src/options.cpp src/summary.cpp src/inputs.cpp src/tool.cpp src/report.cpp
  PUBLIC_DEPS pm::cli pm::evaluation pm::global pm::common
  PRIVATE_DEPS pm::sensor_stage pm::config pm::replay pm::localize pm::plot pm::mapfile pm::sensors pm::msl pm::io
               pm::rosbag pm::command opencv_imgcodecs)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
