# Evaluation against a reference: absolute errors and the pairing of estimates with
# reference poses, the relations metric (Kuemmerle et al. 2009), and the reference
# compass, a test aid kept out of the localiser's path.
pm_add_library(evaluation
  SOURCES src/evaluate.cpp src/relations.cpp src/reference_compass.cpp
          src/reference_compass_config.cpp
  PUBLIC_DEPS pm::replay pm::sensors pm::io pm::common
  PRIVATE_DEPS pm::carmen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
