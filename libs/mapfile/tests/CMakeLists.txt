# The .pmmap format: round trip, documented layout, every kind of damage.
find_package(ZLIB REQUIRED)
pm_add_test(mapfile_unit_test SOURCES pmmap_test.cpp DEPS pm::mapfile ZLIB::ZLIB LABELS unit)

find_package(ZLIB REQUIRED)
pm_add_test(mapfile_3d_test SOURCES pmmap3d_test.cpp DEPS pm::mapfile ZLIB::ZLIB LABELS unit)
