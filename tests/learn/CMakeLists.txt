# Learning: histogram self-calibration, unsupervised radio map learning, learned site files.
trk_add_cmocka_test(test_learn SOURCES test_learn.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_calib SOURCES test_calib.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_devcal SOURCES test_devcal.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_zones SOURCES test_zones.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_n2n SOURCES test_n2n.c learn_fixture.c LIBS trk_static m)
# Argument contracts and edge behaviours of the learning API: learn, hist/calib/devcal, n2n.
trk_add_cmocka_test(test_learn_args SOURCES test_learn_args.c args_fixture.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_learn_args_calib SOURCES test_learn_args_calib.c args_fixture.c learn_fixture.c LIBS trk_static m)
trk_add_cmocka_test(test_learn_args_n2n SOURCES test_learn_args_n2n.c args_fixture.c learn_fixture.c LIBS trk_static m)

# The daemon's learning module (host code: threads, files).
if(TARGET trkd_learn)
  trk_add_host_test(test_relearn SOURCES test_relearn.c learn_fixture.c LIBS trkd_learn trk_static m)
  trk_add_host_test(test_resume SOURCES test_resume.c learn_fixture.c LIBS trkd_learn trk_static m)
  # Crash-safe file replace: .prev kept, names without a directory, argument and I/O errors.
  trk_add_host_test(test_atomic_file SOURCES test_atomic_file.c LIBS trkd_learn trk_static m)
  target_compile_definitions(test_atomic_file PRIVATE TRK_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  # qemu-user (the cross builds' test runner) crashes or hangs on any pthread_create of the
  # guest here, even an empty thread: the worker test runs natively only.
  if(CMAKE_CROSSCOMPILING)
    target_compile_definitions(test_relearn PRIVATE TRK_TEST_NO_THREADS=1)
  endif()
endif()

if(TARGET track-learn AND TARGET track-site)
  add_test(NAME test_track_learn_cli
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
                   "${TRK_TEST_EMULATOR}" $<TARGET_FILE:track-learn> $<TARGET_FILE:track-site>
                   ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/cli)
endif()
