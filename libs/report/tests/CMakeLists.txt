# pm::report: the pictures decoded by OpenCV.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
pm_add_test(report_unit_test
  SOURCES report_test.cpp
  DEPS pm::report pm::evaluation pm::plot pm::sim pm::io opencv_core opencv_imgcodecs
  LABELS unit)
