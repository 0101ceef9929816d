# Body-shadowing compensation: unit tests (models, tables, CSV, tags) and tracking tests on a
# simulated walk with a strong body model (body_sim.c, on the tracker tests' synthetic site).
trk_add_cmocka_test(test_body SOURCES test_body.c LIBS trk_static m)
# Argument and shape contracts: tables, CSV numbers, settings, tag limits, geometry.
trk_add_cmocka_test(test_body_args SOURCES test_body_args.c LIBS trk_static m)
trk_add_cmocka_test(test_body_track SOURCES test_body_track.c body_sim.c
  ${CMAKE_CURRENT_SOURCE_DIR}/../tracker/synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_body_eval SOURCES test_body_eval_ref.c ${CMAKE_CURRENT_SOURCE_DIR}/../tracker/synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_body_fine SOURCES test_body_fine.c ${CMAKE_CURRENT_SOURCE_DIR}/../tracker/synth_site.c LIBS trk_static m)
