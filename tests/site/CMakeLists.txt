# Site model, grid, radio maps, reachability and the compiled site file.
trk_add_cmocka_test(test_site_geom SOURCES test_geom.c LIBS trk_static)
trk_add_cmocka_test(test_site_radio SOURCES test_radio.c LIBS trk_static)
trk_add_cmocka_test(test_site_grid_reach SOURCES test_grid_reach.c LIBS trk_static)
trk_add_cmocka_test(test_sitefile SOURCES test_sitefile.c LIBS trk_static)
trk_add_cmocka_test(test_site_floors SOURCES test_floors.c LIBS trk_static m)

# Host side (daemon/common loaders, track-site CLI): only with the daemon layer.
if(TARGET trkd_common)
  trk_add_cmocka_test(test_site_load SOURCES test_load.c LIBS trkd_common trk_static m)
  trk_host_target(test_site_load)
endif()
if(TARGET track-site)
  add_test(NAME test_track_site_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:track-site>
                   ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR}/data
                   ${CMAKE_CURRENT_BINARY_DIR}/cli)
  set_tests_properties(test_track_site_cli PROPERTIES ENVIRONMENT "TRK_TEST_EMULATOR=${TRK_TEST_EMULATOR}")
endif()
