# pm::replay: a rawlog's own compass, written with MRPT's classes, through the replay.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs)
pm_add_test(replay_unit_test
  SOURCES rawlog_compass_test.cpp
  DEPS pm::replay pm::mrpt_io pm::io mrpt::io mrpt::serialization mrpt::obs
  LABELS unit)
pm_add_test(replay_source_test
  SOURCES log_source_test.cpp stream_test.cpp
  DEPS pm::replay pm::io
  LABELS unit)

# The Radish logs as ROS bags (libs/rosbag's fixture) replay as the CARMEN logs do.
pm_add_test(replay_dataset_test
  SOURCES rosbag_replay_test.cpp
  DEPS pm::replay
  LABELS dataset
  TIMEOUT 300
  FIXTURES rosbag_test_bags)
target_compile_definitions(replay_dataset_test PRIVATE PM_TEST_BAGS="${PM_TEST_BAGS}")
