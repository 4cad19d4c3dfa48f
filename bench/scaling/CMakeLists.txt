pm_add_benchmark(bench_scaling
  SOURCES bench_scaling.cpp
  DEPS pm::match pm::global pm::mapfile pm::sim)
# One process per case (it reports its own memory): docs/performance.md "Scaling".
pm_add_benchmark(campus_bench
  SOURCES campus_bench.cpp
  DEPS pm::match pm::mapfile pm::sim)
