# pm::carmen: synthetic unit tests, plus the real CARMEN logs of ../shared/datasets/radish.
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

pm_add_test(carmen_unit_test
  SOURCES
    carmen_test.cpp
    carmen_stream_test.cpp
  DEPS pm::carmen ZLIB::ZLIB BZip2::BZip2
  LABELS unit)
# The compressed inputs the stream test makes come from pm::io's test helpers.
target_include_directories(carmen_unit_test PRIVATE ${PROJECT_SOURCE_DIR}/libs/io/tests)

pm_add_test(carmen_dataset_test
  SOURCES carmen_dataset_test.cpp
  DEPS pm::carmen
  LABELS dataset
  TIMEOUT 120)
