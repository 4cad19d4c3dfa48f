# pm::replay: a rawlog's own compass, written with MRPT's classes, through the replay.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs)
pm_add_test(replay_unit_test
  SOURCES rawlog_compass_test.cpp
  DEPS pm::replay pm::mrpt_io pm::io mrpt::io mrpt::serialization mrpt::obs
  LABELS unit)
pm_add_test(replay_source_test
  SOURCES log_source_test.cpp
  DEPS pm::replay
  LABELS unit)
