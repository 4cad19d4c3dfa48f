pm_add_benchmark(mapbuild_bench
  SOURCES mapbuild_bench.cpp
  DEPS pm::mapbuild)
