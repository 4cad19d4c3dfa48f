# The versioned .pmmap file: occupancy + distance/gradient field (docs/pmmap-format.md).
find_package(ZLIB REQUIRED)
pm_add_library(mapfile
  SOURCES src/pmmap.cpp src/pmmap_v3.cpp
  PUBLIC_DEPS pm::field pm::io
  PRIVATE_DEPS ZLIB::ZLIB)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
