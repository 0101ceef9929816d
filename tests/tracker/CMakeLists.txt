# The tracker on the synthetic test site with the seed's settings (tracker_fixture.c): contracts,
# paths, time handling, measurements.
trk_add_cmocka_test(test_tracker SOURCES test_tracker.c tracker_fixture.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_paths SOURCES test_tracker_paths.c tracker_fixture.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_time SOURCES test_tracker_time.c tracker_fixture.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_meas SOURCES test_tracker_meas.c tracker_fixture.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_baseline SOURCES test_baseline.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_start_grid SOURCES test_start_grid.c LIBS trk_static m)
# Configuration checks field by field and the entry points' argument errors.
trk_add_cmocka_test(test_tracker_cfg SOURCES test_tracker_cfg.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_v2 SOURCES test_tracker_v2.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_cells SOURCES test_tracker_cells.c synth_site.c LIBS trk_static m)
# The RSS term's kernels against each other and against the term's definition (reads the
# tracker's internal header).
trk_add_cmocka_test(test_rss_term SOURCES test_rss_term.c LIBS trk_static m)
target_include_directories(test_rss_term PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
# The selection of the kept paths against a sort, with and without the spare buffer.
trk_add_cmocka_test(test_select SOURCES test_select.c LIBS trk_static m)
target_include_directories(test_select PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
# The soft outputs' exp(-c) against exp() and its four-lane form against the scalar one.
trk_add_cmocka_test(test_exp_neg SOURCES test_exp_neg.c LIBS m)
target_include_directories(test_exp_neg PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
