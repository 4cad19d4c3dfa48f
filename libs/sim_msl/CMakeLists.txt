# RoboCup MSL simulator: omnidirectional camera images of the field through the vision's
# mirror model, an omnidirectional-drive robot with odometry and compass, ground truth;
# writes MRPT rawlogs (pm-simulate msl). OpenCV for the images, MRPT for the log.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization poses obs img)
pm_add_library(sim_msl
  SOURCES src/render.cpp src/simulator.cpp src/rawlog_writer.cpp src/tool.cpp
  PUBLIC_DEPS pm::common pm::vision pm::mapbuild pm::field opencv_core
  PRIVATE_DEPS pm::cli pm::io opencv_imgproc opencv_imgcodecs mrpt::io mrpt::serialization mrpt::poses
               mrpt::obs mrpt::img)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
