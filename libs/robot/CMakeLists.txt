# pm-robot as a library: the pose datagram and the odometry/compass input format (pure
# codecs), cycle-time accounting, the exploration command, the saved last pose, and the
# fixed-period loop that drives the Localizer from live or replayed sources.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs poses maps)
pm_add_library(robot
  SOURCES src/pose_message.cpp src/input_message.cpp src/cycle_stats.cpp src/exploration.cpp
          src/last_pose.cpp src/periodic.cpp src/replay_source.cpp src/robot_core.cpp
          src/robot_config.cpp src/session_rawlog.cpp src/loop_sources.cpp src/robot_loop.cpp
          src/run_robot.cpp src/tool.cpp src/loop_port.cpp src/command_input.cpp
  PUBLIC_DEPS pm::common pm::localize pm::replay pm::config pm::sensors pm::mapfile pm::command opencv_core
  PRIVATE_DEPS pm::cli pm::io pm::devices pm::sensor_stage mrpt::io mrpt::serialization mrpt::obs mrpt::poses
               mrpt::maps)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
