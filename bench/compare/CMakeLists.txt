# Scores another localiser's trajectory with pm-localize's own scorer
# (scripts/compare-mrpt-pf.sh). Built with the benchmarks, run by the script only.
pm_add_benchmark(pm_score SOURCES pm_score.cpp DEPS pm::cli pm::evaluation pm::carmen pm::io)

# Global localisation on 1 and 2 threads: the first Intel cycle and the way to the decision.
pm_add_benchmark(global_threads_bench SOURCES global_threads_bench.cpp
  DEPS pm::global pm::config pm::mapbuild pm::mapfile pm::replay pm::sensors)
