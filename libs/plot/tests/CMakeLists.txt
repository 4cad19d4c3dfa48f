# pm::plot: the PNGs decoded by OpenCV and looked at pixel by pixel.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
pm_add_test(plot_unit_test SOURCES plot_test.cpp DEPS pm::plot opencv_core opencv_imgcodecs
            LABELS unit)
