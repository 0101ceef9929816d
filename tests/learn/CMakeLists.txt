# Learning: histogram self-calibration, unsupervised radio map learning, learned site files.
trk_add_cmocka_test(test_learn SOURCES test_learn.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_calib SOURCES test_calib.c learn_fixture.c LIBS trk_static m)

# The daemon's learning module (host code: threads, files).
if(TARGET trkd_learn)
  trk_add_host_test(test_relearn SOURCES test_relearn.c learn_fixture.c LIBS trkd_learn trk_static m)
endif()
