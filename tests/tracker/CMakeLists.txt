trk_add_cmocka_test(test_tracker SOURCES test_tracker.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_baseline SOURCES test_baseline.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_start_grid SOURCES test_start_grid.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_v2 SOURCES test_tracker_v2.c synth_site.c LIBS trk_static m)
