# The .pmmap format: round trip (2D and 3D), documented layout, version 1 still read,
# every kind of damage.
find_package(ZLIB REQUIRED)
pm_add_test(mapfile_unit_test SOURCES pmmap_test.cpp pmmap3d_test.cpp DEPS pm::mapfile ZLIB::ZLIB
            LABELS unit)
