pm_add_benchmark(bench_scaling
  SOURCES bench_scaling.cpp
  DEPS pm::match pm::global pm::mapfile pm::sim)
