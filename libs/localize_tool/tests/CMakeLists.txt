# pm-localize end to end: a synthetic run with ground truth and every bad input (unit),
# the command line, and the accuracy targets on the real logs (dataset).
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs)

# The ROS bag tests read the bags libs/rosbag's fixture writes (scripts/make-test-bags.py).
find_package(ZLIB REQUIRED)
pm_add_test(localize_tool_unit_test
  SOURCES tool_test.cpp options_test.cpp rosbag_tool_test.cpp stream_test.cpp start_pose_test.cpp
          bad_input_test.cpp
  DEPS pm::localize_tool pm::sim pm::mapfile pm::msl pm::io mrpt::io mrpt::serialization mrpt::obs
       ZLIB::ZLIB
  LABELS unit
  FIXTURES rosbag_test_bags)
target_compile_definitions(localize_tool_unit_test PRIVATE PM_TEST_BAGS="${PM_TEST_BAGS}")

# examples/consumer built against the build tree's libraries, run by its test.
add_executable(pm_consumer_example ${PROJECT_SOURCE_DIR}/examples/consumer/main.cpp)
target_link_libraries(pm_consumer_example PRIVATE pm::localize pm::replay pm::mapfile pm::io)
pm_add_test(consumer_example_test SOURCES consumer_example_test.cpp DEPS pm::io LABELS unit)
target_compile_definitions(consumer_example_test PRIVATE
                           PM_CONSUMER_EXE="$<TARGET_FILE:pm_consumer_example>")
add_dependencies(consumer_example_test pm_consumer_example)

pm_add_test(localize_tool_dataset_test
  SOURCES dataset_test.cpp rosbag_dataset_test.cpp
  DEPS pm::localize_tool pm::mapbuild pm::io
  LABELS dataset
  TIMEOUT 300
  FIXTURES rosbag_test_bags)
target_compile_definitions(localize_tool_dataset_test PRIVATE PM_TEST_BAGS="${PM_TEST_BAGS}")


# Odometry and sensor faults injected into the Radish logs (docs/odometry-faults.md).
# Each test is six whole-log runs (the clean log and five faults; Intel: 13,600 steps
# each): about 30 s a run on an idle machine, up to 2 min on two cores shared with other
# builds, hence 900 s. A time limit against hangs, not a speed assertion.
pm_add_test(localize_fault_dataset_test
  SOURCES fault_dataset_test.cpp
  DEPS pm::localize_tool pm::mapbuild pm::carmen pm::io
  LABELS dataset
  TIMEOUT 900)

# MSL: simulated camera logs (pm-simulate msl) through pm-localize with configs/msl.ini.
pm_add_test(localize_tool_msl_test
  SOURCES msl_tool_test.cpp
  DEPS pm::localize_tool pm::sim_msl pm::mapbuild pm::msl pm::io
  LABELS unit
  TIMEOUT 300)

# --report's pictures, decoded by OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
pm_add_test(localize_tool_report_test
  SOURCES report_test.cpp
  DEPS pm::localize_tool pm::evaluation pm::plot pm::sim pm::io opencv_core opencv_imgcodecs
  LABELS unit)
