# Site model, grid, radio maps, reachability and the compiled site file.
trk_add_cmocka_test(test_site_geom SOURCES test_geom.c LIBS trk_static)
trk_add_cmocka_test(test_site_radio SOURCES test_radio.c LIBS trk_static)
trk_add_cmocka_test(test_site_grid_reach SOURCES test_grid_reach.c LIBS trk_static)
trk_add_cmocka_test(test_sitefile SOURCES test_sitefile.c LIBS trk_static)
trk_add_cmocka_test(test_site_floors SOURCES test_floors.c LIBS trk_static m)
# trk_plan_check(): every inconsistency with its status and message; compiler argument errors.
trk_add_cmocka_test(test_site_plan_check SOURCES test_plan_check.c LIBS trk_static m)
# Site queries, site file header damage, learned-site provenance: argument and format errors.
trk_add_cmocka_test(test_site_args SOURCES test_site_args.c LIBS trk_static m)
# Radio models across floors (exact floor loss), walls per floor, the 1 mm distance clamp.
trk_add_cmocka_test(test_site_radio_floors SOURCES test_radio_floors.c LIBS trk_static m)

# Host side (daemon/common loaders, track-site CLI): only with the daemon layer.
if(TARGET trkd_common)
  trk_add_cmocka_test(test_site_load SOURCES test_load.c LIBS trkd_common trk_static m)
  trk_host_target(test_site_load)
  # The schema tables (cfgtab.h) the site loader and trackd's config share: every row type.
  trk_add_cmocka_test(test_cfgtab SOURCES test_cfgtab.c LIBS trkd_common trk_static)
  trk_host_target(test_cfgtab)
  # One malformed site JSON per case (written by the test): status and exact message.
  trk_add_cmocka_test(test_site_load_errors SOURCES test_load_errors.c LIBS trkd_common trk_static)
  trk_host_target(test_site_load_errors)
  target_compile_definitions(test_site_load_errors PRIVATE
                             TRK_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  # Occupancy maps: malformed PGM and map YAML with status and exact message.
  trk_add_cmocka_test(test_site_occ_errors SOURCES test_occ_errors.c LIBS trkd_common trk_static)
  trk_host_target(test_site_occ_errors)
  target_compile_definitions(test_site_occ_errors PRIVATE
                             TRK_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
if(TARGET track-site)
  add_test(NAME test_track_site_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:track-site>
                   ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR}/data
                   ${CMAKE_CURRENT_BINARY_DIR}/cli)
  set_tests_properties(test_track_site_cli PROPERTIES ENVIRONMENT "TRK_TEST_EMULATOR=${TRK_TEST_EMULATOR}")
endif()
