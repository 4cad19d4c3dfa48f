# pm-localize as a library: config loading, log replay, evaluation (absolute errors, the
# relations metric, the report pictures) and the tool function.
pm_add_library(localize_tool
  SOURCES src/config.cpp src/replay.cpp src/evaluate.cpp src/tool.cpp src/compass.cpp
          src/report.cpp src/relations.cpp
  PUBLIC_DEPS pm::localize pm::global pm::sensors pm::io pm::mapfile  # report.hpp takes a MapData
  PRIVATE_DEPS pm::mrpt_io pm::plot)
