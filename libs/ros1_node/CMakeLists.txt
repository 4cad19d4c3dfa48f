# pm_localize_node's ROS 1 shell (docs/ros.md, "Running on a ROS robot"): messages and tf
# into the project's types, AMCL's topics, services and parameters, over the
# LocaliserPort that pm-robot's loop implements. Built only when Debian's ROS 1 packages
# are there (cmake/PmRos1.cmake says once what is missing otherwise).
include(PmRos1)
if(NOT PM_HAVE_ROS1)
  return()
endif()
# Not pm_add_library: the shell is linked into the node, never installed or exported (the
# installed CMake package stays free of ROS).
add_library(pm_ros1_node STATIC
  src/convert.cpp src/scan_tf.cpp src/node_params.cpp src/node.cpp src/smooth.cpp)
add_library(pm::ros1_node ALIAS pm_ros1_node)
target_include_directories(pm_ros1_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pm_ros1_node PRIVATE ${PM_WARNINGS})
target_link_libraries(pm_ros1_node
  PUBLIC pm::robot pm::command pm::mapbuild pm::sensors pm::common pm_ros1::ros
  PRIVATE pm::rosbag pm::io mrpt::ros1bridge)
# The node itself: the shell over pm-robot's loop object. Installed where roslaunch looks
# for a package's executables (PREFIX/lib/pm_localize, catkin's libexec folder), in the
# component `ros`.
add_executable(pm_localize_node src/pm_localize_node.cpp)
target_compile_options(pm_localize_node PRIVATE ${PM_WARNINGS})
target_link_libraries(pm_localize_node PRIVATE pm::ros1_node pm::robot pm::mapbuild pm::config)
install(TARGETS pm_localize_node RUNTIME DESTINATION lib/pm_localize COMPONENT ros)
# roslaunch finds a package's executables in PREFIX/lib/PACKAGE of /usr and of the catkin
# workspaces on CMAKE_PREFIX_PATH, which it recognises by their .catkin marker file; a prefix
# other than /usr gets an empty one (docs/ros.md).
install(CODE "if(NOT \"\${CMAKE_INSTALL_PREFIX}\" STREQUAL \"/usr\")
  file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/.catkin\" \"\")
endif()" COMPONENT ros)
# The ROS package (ros/): package.xml and the launch file where rospack and roslaunch look
# for them (PREFIX/share/pm_localize), in the install component `ros` (the Debian package
# pm-localize-ros of cmake/PmInstall.cmake).
install(FILES ${PROJECT_SOURCE_DIR}/ros/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/pm_localize
        COMPONENT ros)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ros/launch DESTINATION ${CMAKE_INSTALL_DATADIR}/pm_localize
        COMPONENT ros)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
