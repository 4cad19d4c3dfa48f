add_executable(pm-lut main.cpp)
target_compile_options(pm-lut PRIVATE ${PM_WARNINGS})
target_link_libraries(pm-lut PRIVATE pm::msl)
