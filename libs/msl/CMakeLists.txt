# MSL files and tools around libs/vision: LUT files, the camera stage (image -> points)
# pm-localize uses, and pm-lut (build, apply, info, calibrate) as a library function.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
pm_add_library(msl
  SOURCES src/lut_file.cpp src/camera.cpp src/lut_tool.cpp src/symmetry.cpp
  PUBLIC_DEPS pm::vision pm::match pm::field pm::io pm::common pm::sensors opencv_core
  PRIVATE_DEPS pm::cli opencv_imgproc opencv_imgcodecs)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
