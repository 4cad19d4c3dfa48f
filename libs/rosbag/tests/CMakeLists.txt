# pm::rosbag against bags written by an independent writer (the Python rosbags package,
# installed from PyPI into a venv in the build folder by the fixture below).
# PM_TEST_BAGS (libs/rosbag/CMakeLists.txt) is where they go; tests elsewhere that read
# them require the fixture rosbag_test_bags.
add_test(NAME rosbag_make_test_bags
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/make-test-bags.sh
                 ${PROJECT_BINARY_DIR}/rosbags-venv ${PM_TEST_BAGS} ${PM_SHARED_DATASETS}/radish)
set_tests_properties(rosbag_make_test_bags PROPERTIES
  FIXTURES_SETUP rosbag_test_bags LABELS unit TIMEOUT 900)

pm_add_test(rosbag_unit_test
  SOURCES rosbag_test.cpp
  DEPS pm::rosbag pm::io
  LABELS unit
  FIXTURES rosbag_test_bags)
target_compile_definitions(rosbag_unit_test PRIVATE PM_TEST_BAGS="${PM_TEST_BAGS}")
