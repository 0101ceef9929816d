# Tracker benchmark: seed fig. 2.9 axes (grid x MP) on an office-sized site. Host program.
add_executable(bench_tracker bench_tracker.c ${PROJECT_SOURCE_DIR}/tests/tracker/synth_site.c)
trk_host_target(bench_tracker)
target_include_directories(bench_tracker PRIVATE ${PROJECT_SOURCE_DIR}/tests/tracker)
target_link_libraries(bench_tracker PRIVATE trk_static m)
