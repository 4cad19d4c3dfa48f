pm_add_benchmark(bench_msl SOURCES bench_msl.cpp DEPS pm::sim_msl pm::msl pm::vision pm::match pm::mapbuild pm::io)
