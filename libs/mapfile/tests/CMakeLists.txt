# The .pmmap format: round trip (2D and 3D), documented layout, version 1 still read,
# every kind of damage; version 3 (sparse blocks, mapped) and the older files beside it.
find_package(ZLIB REQUIRED)
pm_add_test(mapfile_unit_test SOURCES pmmap_test.cpp pmmap3d_test.cpp pmmap_v3_test.cpp
            DEPS pm::mapfile pm::sim ZLIB::ZLIB
            LABELS unit)
