# The pure pieces of pm-robot: datagram and input codecs (with fuzz-like inputs), cycle
# statistics against a brute-force percentile, the exploration rule, the saved pose.
pm_add_test(robot_unit_test
  SOURCES pose_message_test.cpp input_message_test.cpp cycle_stats_test.cpp
          exploration_test.cpp last_pose_test.cpp
  DEPS pm::robot pm::io
  LABELS unit)
