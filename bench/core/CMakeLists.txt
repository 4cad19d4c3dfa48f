pm_add_benchmark(bench_core SOURCES bench_core.cpp DEPS pm::match pm::match_ceres pm::sim pm::track)
