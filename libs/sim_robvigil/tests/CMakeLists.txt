# RobVigil end to end on simulated runs in ../shared/datasets/octomap/geb079.bt: the
# scenario through the Localizer, and pm-localize / pm-simulate as a user runs them.
pm_add_test(sim_robvigil_dataset_test
  SOURCES robvigil_test.cpp robvigil_tool_test.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::localize pm::config pm::localize_tool pm::io
  LABELS dataset
  TIMEOUT 300)
# The 3D lidar (docs/lidar3d.md): simulated VLP-16 runs in geb079 and a larger building the
# test writes with the OctoMap library, from the rawlog and the ROS 1 bag (read also by
# ROS's `rosbag info`).
find_package(octomap REQUIRED)
pm_add_test(sim_lidar3d_dataset_test
  SOURCES lidar3d_test.cpp lidar3d_seeds.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::rosbag pm::sensor_stage pm::localize pm::config
       pm::io ${OCTOMAP_LIBRARIES}
  LABELS dataset
  TIMEOUT 600)
target_include_directories(sim_lidar3d_dataset_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
