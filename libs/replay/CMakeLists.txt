# Log sources: CARMEN logs and MRPT rawlogs -> odometry/scan/compass events, one at a time
# (LogSource), for pm-localize and the on-robot program. MRPT stays private (pm::mrpt_io).
pm_add_library(replay
  SOURCES src/replay.cpp
  PUBLIC_DEPS pm::sensors pm::common
  PRIVATE_DEPS pm::io pm::mrpt_io)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
