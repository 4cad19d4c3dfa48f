# pm::mapbuild: synthetic unit tests (sources, the tool end to end on bad input) and
# dataset checks against the radish corrected-map pictures and MRPT's demo maps, and the
# 3D field of geb079.bt against its OctoMap (with the OctoMap bad inputs).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(MRPT 2.5 REQUIRED COMPONENTS maps obs io serialization poses)
find_package(octomap REQUIRED)

pm_add_test(mapbuild_unit_test
  SOURCES sources_test.cpp tool_test.cpp scan_sources_test.cpp
  DEPS pm::mapbuild pm::sim mrpt::maps mrpt::obs mrpt::io mrpt::serialization mrpt::poses
  LABELS unit)

pm_add_test(mapbuild_dataset_test
  SOURCES dataset_test.cpp octomap_test.cpp octree_stream_test.cpp
  DEPS pm::mapbuild opencv_core opencv_imgproc opencv_imgcodecs ${OCTOMAP_LIBRARIES}
  LABELS dataset
  TIMEOUT 120)
target_include_directories(mapbuild_dataset_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
