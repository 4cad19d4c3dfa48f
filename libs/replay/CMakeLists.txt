# Log sources: CARMEN logs, MRPT rawlogs and ROS bags -> odometry/scan/compass/image events,
# one at a time (LogSource), each read in a stream, for pm-localize and the on-robot
# program. MRPT stays private (pm::mrpt_io). The event type itself is pm::replay_event
# (event/), low enough for pm::mrpt_io and pm::rosbag to make the events directly.
add_subdirectory(event)
pm_add_library(replay
  SOURCES src/replay.cpp
  PUBLIC_DEPS pm::replay_event pm::sensors pm::common
  PRIVATE_DEPS pm::io pm::carmen pm::mrpt_io pm::rosbag)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
