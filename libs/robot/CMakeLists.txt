# pm-robot as a library: the pose datagram and the odometry/compass input format (pure
# codecs), cycle-time accounting, the exploration command, the saved last pose, and the
# fixed-period loop that drives the Localizer from live or replayed sources.
pm_add_library(robot
  SOURCES src/pose_message.cpp src/input_message.cpp src/cycle_stats.cpp src/exploration.cpp
          src/last_pose.cpp src/periodic.cpp src/tool.cpp
  PUBLIC_DEPS pm::common
  PRIVATE_DEPS pm::io pm::devices)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
