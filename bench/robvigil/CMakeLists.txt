pm_add_benchmark(bench_robvigil SOURCES robvigil_bench.cpp DEPS pm::match pm::mapbuild pm::mapfile)
# Not a benchmark: writes the synthetic building the performance figures are measured on.
add_executable(make_building make_building.cpp)
target_compile_options(make_building PRIVATE ${PM_WARNINGS})
# Not a benchmark: what a sparse-block layout would store for a 3D .pmmap.
add_executable(field3d_blocks field3d_blocks.cpp)
target_compile_options(field3d_blocks PRIVATE ${PM_WARNINGS})
target_link_libraries(field3d_blocks PRIVATE pm::mapfile)
