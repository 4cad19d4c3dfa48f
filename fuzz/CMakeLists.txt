# Fuzz targets for the readers of files users hand us (docs/testing.md, "Fuzzing").
# One LLVMFuzzerTestOneInput per reader in <name>_fuzz.cpp. With PM_FUZZ (clang) they are
# libFuzzer programs for scripts/fuzz.sh; otherwise replay_main.cpp turns each into a
# program that runs every file of its seed corpus and of its regression folder (inputs
# that once crashed), which ctest runs as fuzz_regression_<name>.

set(PM_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set(PM_FUZZ_REGRESSIONS ${CMAKE_CURRENT_SOURCE_DIR}/regressions)

function(pm_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_compile_options(fuzz_${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  if(PM_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    set(replay_args)
  endif()
  if(PM_BUILD_TESTS)
    # Missing corpus folders fail the test (CONVENTIONS §5), never skip.
    add_test(NAME fuzz_regression_${name}
             COMMAND fuzz_${name} ${replay_args} ${PM_FUZZ_CORPUS}/${name}
                     ${PM_FUZZ_REGRESSIONS}/${name})
    set_tests_properties(fuzz_regression_${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
endfunction()

pm_add_fuzzer(pmmap DEPS pm::mapfile)
pm_add_fuzzer(carmen DEPS pm::carmen)
pm_add_fuzzer(ini DEPS pm::io)
pm_add_fuzzer(ros_yaml DEPS pm::mapbuild)
pm_add_fuzzer(rawlog DEPS pm::mrpt_io pm::io)
pm_add_fuzzer(ros1_bag DEPS pm::rosbag pm::io)
pm_add_fuzzer(mcap DEPS pm::rosbag pm::io)
pm_add_fuzzer(sqlite DEPS pm::rosbag pm::io)
pm_add_fuzzer(lut DEPS pm::vision pm::io ZLIB::ZLIB)
pm_add_fuzzer(octomap DEPS pm::mapbuild pm::io)
pm_add_fuzzer(robot_input DEPS pm::robot)
