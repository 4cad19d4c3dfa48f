# pm::evaluation: the relations metric and the NEES against analytically known errors, and the
# reference compass (a test aid) and its [compass] loader.
pm_add_test(evaluation_unit_test
  SOURCES relations_test.cpp reference_compass_test.cpp reference_compass_config_test.cpp
    nees_test.cpp
  DEPS pm::evaluation pm::io
  LABELS unit)
