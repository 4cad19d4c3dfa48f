add_executable(pm-simulate main.cpp)
target_link_libraries(pm-simulate PRIVATE pm::sim_robvigil)
