trk_add_cmocka_test(test_tracker SOURCES test_tracker.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_baseline SOURCES test_baseline.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_start_grid SOURCES test_start_grid.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_v2 SOURCES test_tracker_v2.c synth_site.c LIBS trk_static m)
# The vector cost kernel against its scalar loop (reads the tracker's internal header).
trk_add_cmocka_test(test_tracker_simd SOURCES test_sse_simd.c LIBS trk_static m)
target_include_directories(test_tracker_simd PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
