find_package(ZLIB REQUIRED)
pm_add_test(mapfile_3d_test SOURCES pmmap3d_test.cpp DEPS pm::mapfile ZLIB::ZLIB LABELS unit)
