# pm-localize as a library: config loading, log replay, evaluation and the tool function.
pm_add_library(localize_tool
  SOURCES src/config.cpp src/replay.cpp src/evaluate.cpp src/tool.cpp
  PUBLIC_DEPS pm::localize pm::sensors pm::io
  PRIVATE_DEPS pm::mapfile pm::mrpt_io)
