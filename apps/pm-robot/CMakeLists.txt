add_executable(pm-robot main.cpp)
target_compile_options(pm-robot PRIVATE ${PM_WARNINGS})
target_link_libraries(pm-robot PRIVATE pm::robot)
