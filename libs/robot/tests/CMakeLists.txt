# The pure pieces of pm-robot: datagram and input codecs (with fuzz-like inputs), cycle
# statistics against a brute-force percentile, the exploration rule, the saved pose.
pm_add_test(robot_unit_test
  SOURCES pose_message_test.cpp input_message_test.cpp cycle_stats_test.cpp
          exploration_test.cpp last_pose_test.cpp robot_config_test.cpp
  DEPS pm::robot pm::devices pm::io
  LABELS unit)

# pm-robot end to end on the replay source over loopback UDP: the first 100/300 scans of
# the Intel log (a few seconds each at 10x), compared with pm-localize; the faults.
pm_add_test(robot_replay_test
  SOURCES robot_replay_test.cpp robot_tool_test.cpp
  DEPS pm::robot pm::devices pm::localize_tool pm::mapbuild pm::io
  LABELS dataset
  TIMEOUT 300)

# pm-robot as a process under SIGUSR1 / SIGTERM / SIGINT.
pm_add_test(robot_signal_test
  SOURCES robot_signal_test.cpp
  DEPS pm::robot pm::devices pm::localize_tool pm::mapbuild pm::mrpt_io pm::io
  LABELS dataset
  TIMEOUT 120)
target_compile_definitions(robot_signal_test PRIVATE PM_ROBOT_EXE="$<TARGET_FILE:pm-robot>")
add_dependencies(robot_signal_test pm-robot)
