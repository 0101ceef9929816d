trk_add_cmocka_test(test_status SOURCES test_status.c LIBS trk_static)
