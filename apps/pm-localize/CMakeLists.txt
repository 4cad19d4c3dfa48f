add_executable(pm-localize main.cpp)
target_compile_options(pm-localize PRIVATE ${PM_WARNINGS})
target_link_libraries(pm-localize PRIVATE pm::localize_tool)
