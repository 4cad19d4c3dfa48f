# Scores another localiser's trajectory with pm-localize's own scorer
# (scripts/compare-mrpt-pf.sh). Built with the benchmarks, run by the script only.
pm_add_benchmark(pm_score SOURCES pm_score.cpp DEPS pm::cli pm::evaluation pm::io)
