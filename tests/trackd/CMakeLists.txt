# trackd tests: unit tests of the aggregator/registry/config, and script tests that run the
# real trackd binary (replay regression, pty, config errors, CAN) through ${TRK_TEST_EMULATOR}.
if(NOT TARGET trackd)
  return()
endif()

add_executable(trkd-gen-capture gen_capture.c)
trk_host_target(trkd-gen-capture)
target_link_libraries(trkd-gen-capture PRIVATE trkd_capture trka_static trk_static m)

trk_add_host_test(test_trackd_agg SOURCES test_trackd_agg.c LIBS trkd_core)
trk_add_host_test(test_trackd_combine SOURCES test_trackd_combine.c LIBS trkd_core)
trk_add_host_test(test_trackd_emit SOURCES test_trackd_emit.c LIBS trkd_core)
# The config parser on one malformed document per range check (status and exact message).
trk_add_host_test(test_trackd_config SOURCES test_trackd_config.c LIBS trkd_core)
# docs/config.md's key tables are what the parser's schema prints (trkd-cfgdoc).
add_test(NAME trkd_cfgdoc COMMAND trkd-cfgdoc --check ${PROJECT_SOURCE_DIR}/docs/config.md)
# Site loading (JSON compiled at start, site files, errors) and body models of the tracking core.
trk_add_host_test(test_trackd_track SOURCES test_trackd_track.c LIBS trkd_core)
target_compile_definitions(test_trackd_track PRIVATE TRK_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# The live map's /site.json: the test site's geometry, a site without its plan, the AP ids.
trk_add_host_test(test_trackd_sitejson SOURCES test_trackd_sitejson.c LIBS trkd_core)
# systemd notifications: no socket, bad socket names, path and abstract sockets, the watchdog.
trk_add_host_test(test_trackd_notify SOURCES test_trackd_notify.c LIBS trkd_core)
target_compile_definitions(test_trackd_notify PRIVATE TRK_TEST_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The test site, compiled from tests/trackd/site.json by the real site compiler.
set(TRKD_TEST_SITE ${CMAKE_CURRENT_BINARY_DIR}/trackd-test.site)
add_custom_command(OUTPUT ${TRKD_TEST_SITE}
  COMMAND ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:track-site> compile
          ${CMAKE_CURRENT_SOURCE_DIR}/site.json -o ${TRKD_TEST_SITE}
  DEPENDS track-site ${CMAKE_CURRENT_SOURCE_DIR}/site.json
  COMMENT "Compiling the trackd test site")
add_custom_target(trkd_test_site ALL DEPENDS ${TRKD_TEST_SITE})

add_test(NAME trackd_replay
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_replay.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})

trk_add_host_test(test_trackd_can SOURCES test_trackd_can.c LIBS trkd_core)
trk_add_host_test(test_trackd_gateways SOURCES test_trackd_gateways.c LIBS trkd_core)
trk_add_host_test(test_trackd_can_live SOURCES test_trackd_can_live.c LIBS trkd_core)
set_tests_properties(test_trackd_can_live PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME trackd_tag_offset
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_offset.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME trackd_pty
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_pty.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME trackd_config_errors
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_config_errors.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME trackd_record_roundtrip
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_record.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME trackd_replay_missing_expected
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_replay.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR} --self-test-missing)
add_test(NAME trackd_signals
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_signals.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME trackd_pcap
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_pcap.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(trackd_pcap PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME trackd_mqtt_away
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_mqtt_away.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(trackd_mqtt_away PROPERTIES SKIP_RETURN_CODE 77)
# Several gateways (issue 20): edge trackds -> mosquitto -> a tracking trackd, a gateway restarted.
add_test(NAME trackd_mqtt_gateways
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_gateways.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(trackd_mqtt_gateways PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# Per-tag calibration: joint estimate, state directory, restart, corrupt state (issue 14).
if(TARGET track-site)
  add_test(NAME trackd_calib
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_calib.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
            $<TARGET_FILE:track-site> ${TRKD_TEST_SITE} ${CMAKE_CURRENT_BINARY_DIR}/calib)
endif()
# Two floors (issue 22): examples/two-floor compiled, a walk up the stairs replayed, .chk.
if(TARGET track-site)
  add_test(NAME trackd_floors
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_floors.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
            $<TARGET_FILE:track-site> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/floors)
endif()
# Learning wired into trackd (docs/learning.md): switch, rejection, provenance, on a replay.
if(TARGET track-learn AND TARGET track-site)
  add_test(NAME trackd_learn
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_learn.sh "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
            $<TARGET_FILE:track-site> $<TARGET_FILE:track-learn> ${TRKD_TEST_SITE}
            ${CMAKE_CURRENT_BINARY_DIR}/learn)
endif()
# The fault suite (issue 17): stalled readers, write errors, ulimit -f, disk full, truncated
# captures, floods, unplug/replug, watchdog, broker kill and hang (tests/trackd/faults.py).
add_test(NAME trackd_faults
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/faults.py "${TRK_TEST_EMULATOR}" $<TARGET_FILE:trackd>
          ${TRKD_TEST_SITE} ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:trkd-gen-capture>)
set_tests_properties(trackd_faults PROPERTIES TIMEOUT 600)

# Corpus replay of the daemon's fuzz targets (fuzz/targets.cmake): every seed and its
# prefixes through the same LLVMFuzzerTestOneInput, with the sanitizers of this build.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
foreach(t IN LISTS TRKD_FUZZ_TARGETS)
  trkd_fuzz_sources(${t} _src)
  list(GET _src 0 _main)
  add_executable(fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/replay.c ${_main})
  trk_host_target(fuzz_replay_${t})
  target_link_libraries(fuzz_replay_${t} PRIVATE trkd_core)
  add_test(NAME trackd_fuzz_replay_${t}
           COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
endforeach()
