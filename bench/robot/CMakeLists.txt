pm_add_benchmark(bench_robot_cycle
  SOURCES bench_robot_cycle.cpp
  DEPS pm::robot pm::mapbuild pm::io)
