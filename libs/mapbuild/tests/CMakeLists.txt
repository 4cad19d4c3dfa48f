find_package(octomap REQUIRED)
pm_add_test(mapbuild_octomap_test
  SOURCES octomap_test.cpp
  DEPS pm::mapbuild ${OCTOMAP_LIBRARIES}
  LABELS dataset
  TIMEOUT 120)
target_include_directories(mapbuild_octomap_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
