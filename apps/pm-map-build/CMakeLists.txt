add_executable(pm-map-build main.cpp)
target_compile_options(pm-map-build PRIVATE ${PM_WARNINGS})
target_link_libraries(pm-map-build PRIVATE pm::mapbuild)
