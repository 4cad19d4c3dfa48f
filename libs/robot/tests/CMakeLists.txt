# The pure pieces of pm-robot: datagram and input codecs (with fuzz-like inputs), cycle
# statistics against a brute-force percentile, the exploration rule, the saved pose, the
# example configs; RobotCore in the simulated rooms world (tracking, health, exploration)
# and the replay source's pacing and fault injection on hand-made events; the loop object
# as a shell drives it, its command input, and a commanded session replayed by pm-localize.
pm_add_test(robot_unit_test
  SOURCES pose_message_test.cpp input_message_test.cpp cycle_stats_test.cpp
          exploration_test.cpp last_pose_test.cpp robot_config_test.cpp robot_core_test.cpp
          replay_source_test.cpp robot_bad_input_test.cpp robot_loop_test.cpp
          loop_sources_test.cpp robot_command_replay_test.cpp
  DEPS pm::robot pm::devices pm::sim pm::field pm::mapfile pm::io pm::localize_tool
  LABELS unit)
# loop_sources_test checks a private piece of the loop (the bounded UDP drain).
target_include_directories(robot_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)

# pm-robot end to end on the replay source over loopback UDP, on the first 15/100/300/900
# scans of the Intel log (a few seconds each at 10x): compared with pm-localize, the
# faults, the start pose, bad configs; and the executable under SIGUSR1/SIGTERM/SIGINT.
pm_add_test(robot_dataset_test
  SOURCES robot_replay_test.cpp robot_tool_test.cpp robot_signal_test.cpp
  DEPS pm::robot pm::devices pm::localize_tool pm::mapbuild pm::mrpt_io pm::io
  LABELS dataset
  TIMEOUT 300)
target_compile_definitions(robot_dataset_test PRIVATE PM_ROBOT_EXE="$<TARGET_FILE:pm-robot>")
add_dependencies(robot_dataset_test pm-robot)

# pm-robot with the tilting laser and the MSL camera, end to end on short simulated runs
# (pm-simulate robvigil in ../shared/datasets/octomap/geb079.bt, 10 s; pm-simulate msl,
# 3 s) replayed at a speed factor over loopback UDP, against pm-localize on the same log
# and config; and the 2D map a tilting-laser config refuses.
pm_add_test(robot_sensors_dataset_test
  SOURCES robot_sensors_test.cpp
  DEPS pm::robot pm::devices pm::localize_tool pm::mapbuild pm::sim_robvigil pm::sim_msl pm::io
  LABELS dataset
  TIMEOUT 300)

# pm-robot with a live VLP-16 through MRPT's CVelodyneScanner: a simulated lidar run in
# ../shared/datasets/octomap/geb079.bt (4 s) encoded as the sensor's packets into a pcap
# file (the devices tests' encoder), played by the driver into the loop (~4 s: the
# driver's 100 ms between turns); the live lidar's config checks.
pm_add_test(robot_velodyne_dataset_test
  SOURCES robot_velodyne_test.cpp
  DEPS pm::robot pm::devices pm::mapbuild pm::sim_robvigil pm::replay pm::config pm::io pm::localize
       pm::mapfile pm::sensor_stage pm::localize_tool mrpt::obs
  LABELS dataset
  TIMEOUT 300)
target_include_directories(robot_velodyne_dataset_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../devices/tests)
