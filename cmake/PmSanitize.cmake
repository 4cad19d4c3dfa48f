# PM_SANITIZE (sanitizers for every target) and PM_FUZZ (libFuzzer instrumentation).
# Set before any target is made, so MRPT-facing code, tests and apps are all covered.

if(PM_SANITIZE)
  # -fno-sanitize-recover: an UndefinedBehaviorSanitizer report aborts the test, so ctest
  # fails instead of printing a line nobody reads.
  add_compile_options(-fsanitize=${PM_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${PM_SANITIZE})
  message(STATUS "pm: sanitizers ${PM_SANITIZE}")
endif()

if(PM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PM_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
  endif()
  # Coverage instrumentation for every library; the fuzz programs add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
