# pm::mapbuild: synthetic unit tests (sources, the tool end to end on bad input) and
# dataset checks against the radish corrected-map pictures and MRPT's demo maps.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(MRPT 2.5 REQUIRED COMPONENTS maps obs io serialization poses)

pm_add_test(mapbuild_unit_test
  SOURCES sources_test.cpp tool_test.cpp scan_sources_test.cpp
  DEPS pm::mapbuild pm::sim mrpt::maps mrpt::obs mrpt::io mrpt::serialization mrpt::poses
  LABELS unit)

pm_add_test(mapbuild_dataset_test
  SOURCES dataset_test.cpp
  DEPS pm::mapbuild opencv_core opencv_imgproc opencv_imgcodecs
  LABELS dataset
  TIMEOUT 120)
