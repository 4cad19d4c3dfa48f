# PNG pictures for people: the map with things drawn on it, line and bar charts.
# No file I/O (callers write the bytes through pm::io); OpenCV stays private.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
pm_add_library(plot
  SOURCES src/canvas.cpp src/map_canvas.cpp src/chart.cpp
  PUBLIC_DEPS pm::field pm::common
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
