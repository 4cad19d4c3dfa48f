# A program of its own that uses the installed pm-localize libraries (docs/install.md):
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.22)
project(pm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(pm_localize 0.1 REQUIRED)
add_executable(pm-consumer main.cpp)
target_link_libraries(pm-consumer PRIVATE pm::localize pm::replay pm::mapfile pm::io)
