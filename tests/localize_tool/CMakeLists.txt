# pm::plot and pm-localize's accuracy outputs (report pictures, relations metric):
# synthetic unit tests. OpenCV decodes the PNGs the tests look at.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)

pm_add_test(plot_unit_test
  SOURCES plot_test.cpp
  DEPS pm::plot opencv_core opencv_imgcodecs
  LABELS unit)

pm_add_test(localize_tool_unit_test
  SOURCES report_test.cpp relations_test.cpp
  DEPS pm::localize_tool pm::plot pm::sim opencv_core opencv_imgcodecs
  LABELS unit)
