pm_add_benchmark(bench_scaling
  SOURCES bench_scaling.cpp
  DEPS pm::match pm::global pm::mapfile pm::sim)
# One process per case (it reports its own memory): docs/performance.md "Scaling".
pm_add_benchmark(campus_bench
  SOURCES campus_bench.cpp
  DEPS pm::match pm::global pm::mapfile pm::sim)
# The pictures of docs/performance.md "Scaling" from the figures the runs printed.
add_executable(scaling_plots scaling_plots.cpp)
target_compile_options(scaling_plots PRIVATE ${PM_WARNINGS})
target_link_libraries(scaling_plots PRIVATE pm::plot)
