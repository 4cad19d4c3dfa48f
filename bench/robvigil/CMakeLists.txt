pm_add_benchmark(bench_robvigil SOURCES robvigil_bench.cpp DEPS pm::match pm::mapbuild pm::mapfile)
# Not a benchmark: writes the synthetic building the performance figures are measured on.
add_executable(make_building make_building.cpp)
target_compile_options(make_building PRIVATE ${PM_WARNINGS})
