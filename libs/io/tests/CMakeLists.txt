# pm::io: synthetic unit tests (the CARMEN reader's: libs/carmen/tests).
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)

pm_add_test(io_unit_test
  SOURCES
    error_atomic_test.cpp
    progress_test.cpp
    compressed_test.cpp
    ini_test.cpp
    tum_test.cpp
    file_kind_number_test.cpp
    stream_test.cpp
    binary_input_test.cpp
  DEPS pm::io ZLIB::ZLIB BZip2::BZip2
  LABELS unit)

