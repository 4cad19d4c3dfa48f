add_executable(pm-simulate main.cpp)
target_compile_options(pm-simulate PRIVATE ${PM_WARNINGS})
target_link_libraries(pm-simulate PRIVATE pm::sim_msl)
