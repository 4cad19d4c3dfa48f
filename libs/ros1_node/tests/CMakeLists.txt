# The node's parts without a master: messages in -> project types out against values
# written by hand, a received map against pm-map-build on its yaml, tf at the scan's
# stamp from a hand-filled tf2 buffer, the parameters, which steps the loop port takes.
pm_add_test(ros1_node_unit_test
  SOURCES convert_test.cpp scan_tf_test.cpp node_params_test.cpp smooth_test.cpp
          loop_port_test.cpp
  DEPS pm::ros1_node pm::mapbuild pm::io
  LABELS unit)

# The shell over a fake port, driven through a real master by node_ros_test.py.
add_executable(pm_ros1_fake_node fake_port_node.cpp)
target_compile_options(pm_ros1_fake_node PRIVATE ${PM_WARNINGS})
target_link_libraries(pm_ros1_fake_node PRIVATE pm::ros1_node)

# The Intel log as a ROS 1 bag (tests/ros/make_intel_bag.py with Debian's rosbag API),
# checked with `rosbag info` and against the rosbags-written bag of libs/rosbag's tests.
set(PM_ROS1_BAGS ${PROJECT_BINARY_DIR}/ros1-bags)
set(PM_ROS_HARNESS ${PROJECT_SOURCE_DIR}/tests/ros)
add_test(NAME ros1_make_intel_bag
         COMMAND ${PM_ROS_HARNESS}/make_intel_bag.sh ${PM_ROS1_PYTHON}
                 ${PM_SHARED_DATASETS}/radish ${PM_ROS1_BAGS})
# It requires the rosbags-written bags as well, so that a test needing both asks for this
# one fixture (pm_add_test passes one fixture name through gtest_discover_tests).
set_tests_properties(ros1_make_intel_bag PROPERTIES
  FIXTURES_SETUP ros1_intel_bag FIXTURES_REQUIRED rosbag_test_bags LABELS "dataset;ros"
  TIMEOUT 300)
add_test(NAME ros1_intel_bag_info
         COMMAND ${PM_ROS1_PYTHON} ${PM_ROS_HARNESS}/check_bag_info.py ${PM_ROS1_BAGS}/intel.bag
                 ${PM_SHARED_DATASETS}/radish/intel.clf.bz2)
set_tests_properties(ros1_intel_bag_info PROPERTIES
  FIXTURES_REQUIRED ros1_intel_bag LABELS "dataset;ros" TIMEOUT 120)
pm_add_test(ros1_node_dataset_test
  SOURCES intel_bag_test.cpp
  DEPS pm::rosbag
  LABELS dataset
  FIXTURES ros1_intel_bag)
target_compile_definitions(ros1_node_dataset_test PRIVATE
  PM_INTEL_BAG="${PM_ROS1_BAGS}/intel.bag" PM_TEST_BAGS="${PM_TEST_BAGS}")

# Through a real master (tests/ros/pm_ros_harness.py): the harness itself, then the shell
# over the fake port. One ctest per unittest case.
function(pm_ros_python_tests file class dir)
  cmake_parse_arguments(ARG "" "" "CASES;ENV;FIXTURES" ${ARGN})
  foreach(case IN LISTS ARG_CASES)
    set(name ros1_${class}.${case})
    add_test(NAME ${name}
             COMMAND ${PM_ROS1_PYTHON} -W ignore::ResourceWarning -m unittest -v
                     ${file}.${class}.${case}
             WORKING_DIRECTORY ${dir})
    set_tests_properties(${name} PROPERTIES LABELS "ros" TIMEOUT 300
                         ENVIRONMENT "PM_ROS_HARNESS=${PM_ROS_HARNESS};${ARG_ENV}")
    if(ARG_FIXTURES)
      set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED "${ARG_FIXTURES}")
    endif()
  endforeach()
endfunction()
pm_ros_python_tests(harness_test Harness ${PM_ROS_HARNESS}
  CASES test_master_comes_up_on_the_chosen_port_for_the_test_only
        test_a_topic_round_trips_into_the_recorder test_master_is_gone_after
        test_master_is_stopped_when_the_command_fails
        test_master_is_stopped_when_the_harness_is_terminated)
pm_ros_python_tests(node_ros_test NodeThroughRos ${CMAKE_CURRENT_SOURCE_DIR}
  CASES test_bag_scans_reach_the_port_with_tf_at_their_stamps_and_poses_come_back
        test_malformed_initialpose_is_refused_with_a_log_line test_services_reach_the_port
        test_map_topic_reaches_the_port test_unknown_parameter_stops_the_node_and_amcls_are_listed
  ENV "PM_FAKE_NODE=$<TARGET_FILE:pm_ros1_fake_node>;PM_INTEL_BAG=${PM_ROS1_BAGS}/intel.bag;PM_INTEL_LOG=${PM_SHARED_DATASETS}/radish/intel.clf.bz2"
  FIXTURES ros1_intel_bag)

# package.xml and the launch file as installed by cmake --install, resolved by roslaunch.
add_test(NAME ros1_package_installs_and_the_launch_file_resolves
         COMMAND bash ${PM_ROS_HARNESS}/install_package_test.sh ${PROJECT_BINARY_DIR}
                 ${PM_ROS1_PYTHON})
set_tests_properties(ros1_package_installs_and_the_launch_file_resolves PROPERTIES
  LABELS ros TIMEOUT 120)

# The real node (the shell over pm-robot's loop object) through a real master on the first
# 600 Intel scans, against pm-localize on the same bag; the map is pm-map-build's from the
# SLAM-corrected log, as the dataset tests build it.
set(PM_ROS1_MAPS ${PROJECT_BINARY_DIR}/ros1-maps)
file(MAKE_DIRECTORY ${PM_ROS1_MAPS})
add_test(NAME ros1_make_intel_map
         COMMAND pm-map-build ${PM_SHARED_DATASETS}/radish/intel-corrected.log.gz
                 --out ${PM_ROS1_MAPS}/intel.pmmap --quiet)
set_tests_properties(ros1_make_intel_map PROPERTIES
  FIXTURES_SETUP ros1_intel_map LABELS "dataset;ros" TIMEOUT 300)
pm_ros_python_tests(loop_node_ros_test LoopNodeThroughRos ${CMAKE_CURRENT_SOURCE_DIR}
  CASES test_intel_bag_every_scan_gives_pm_localizes_pose_within_1mm
        test_restart_resumes_from_the_saved_pose_and_checks_it_after_the_robot_was_moved
        test_map_arriving_after_the_node_then_set_map_to_a_second_map
        test_global_localization_from_a_wrong_start_and_initialpose_after_a_kidnap
        test_the_installed_launch_file_starts_the_node
  ENV "PM_BUILD_DIR=${PROJECT_BINARY_DIR};PM_NODE=$<TARGET_FILE:pm_localize_node>;PM_MAP_BUILD=$<TARGET_FILE:pm-map-build>;PM_LOCALIZE=$<TARGET_FILE:pm-localize>;PM_INTEL_BAG600=${PM_ROS1_BAGS}/intel-600.bag;PM_INTEL_MAP=${PM_ROS1_MAPS}/intel.pmmap;PM_CONFIG=${PROJECT_SOURCE_DIR}/configs/radish.ini"
  FIXTURES ros1_intel_bag ros1_intel_map)

# The real node with a 3D lidar (issue 25): pm-simulate's VLP-16 in geb079 (3 s at 1 m/s,
# 25 people) as a ROS 1 bag, played through a real master, against pm-localize on the
# same bag; the map is pm-map-build's band of the OctoMap, as docs/lidar3d.md builds it.
set(PM_ROS1_LIDAR ${PROJECT_BINARY_DIR}/ros1-lidar)
file(MAKE_DIRECTORY ${PM_ROS1_LIDAR})
add_test(NAME ros1_make_lidar_run
         COMMAND pm-map-build ${PM_SHARED_DATASETS}/octomap/geb079.bt
                 --out ${PM_ROS1_LIDAR}/geb079.pmmap --quiet)
add_test(NAME ros1_make_lidar_bag
         COMMAND pm-simulate robvigil --sensor lidar3d --map ${PM_SHARED_DATASETS}/octomap/geb079.bt
                 --out ${PM_ROS1_LIDAR}/run --seconds 3 --people 25 --speed 1 --no-planar
                 --bag ${PM_ROS1_LIDAR}/run/run.bag)
# The tilting laser (METHOD 5): the simulator's run (3 s at 0.4 m/s, as the lidar3d
# dataset test's tilting run but shorter) with its moving laser frame in tf.
add_test(NAME ros1_make_tilting_bag
         COMMAND pm-simulate robvigil --sensor tilting --map ${PM_SHARED_DATASETS}/octomap/geb079.bt
                 --out ${PM_ROS1_LIDAR}/tilt --seconds 3 --people 25 --speed 0.4 --no-planar
                 --bag ${PM_ROS1_LIDAR}/tilt/run.bag)
set_tests_properties(ros1_make_lidar_run ros1_make_lidar_bag ros1_make_tilting_bag PROPERTIES
  FIXTURES_SETUP ros1_lidar_run LABELS "dataset;ros" TIMEOUT 300)
pm_ros_python_tests(lidar_node_ros_test LidarNodeThroughRos ${CMAKE_CURRENT_SOURCE_DIR}
  CASES test_simulated_lidar_bag_every_sweep_gives_pm_localizes_pose_within_1mm
        test_a_scan_is_refused_and_the_node_waits_for_clouds
        test_simulated_tilting_laser_bag_every_scan_gives_pm_localizes_pose_within_1mm
  ENV "PM_NODE=$<TARGET_FILE:pm_localize_node>;PM_LOCALIZE=$<TARGET_FILE:pm-localize>;PM_LIDAR_RUN=${PM_ROS1_LIDAR}/run;PM_TILTING_RUN=${PM_ROS1_LIDAR}/tilt;PM_TILTING_CONFIG=${PROJECT_SOURCE_DIR}/configs/robvigil.ini;PM_LIDAR_MAP=${PM_ROS1_LIDAR}/geb079.pmmap;PM_CONFIG=${PROJECT_SOURCE_DIR}/configs/lidar3d.ini"
  FIXTURES ros1_lidar_run)
