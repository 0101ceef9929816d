# Publishers of trackd: JSON encoding, stdout, socket, the live map (real libmicrohttpd),
# MQTT (real mosquitto), pcapng (tshark).
trk_add_host_test(test_publish_json SOURCES test_publish_json.c LIBS trkd_publish m)
trk_add_host_test(test_publish_sink SOURCES test_publish_sink.c LIBS trkd_publish)
trk_add_host_test(test_publish_sock SOURCES test_publish_sock.c LIBS trkd_publish)
trk_add_host_test(test_publish_web SOURCES test_publish_web.c LIBS trkd_publish)
trk_add_host_test(test_publish_mqtt SOURCES test_publish_mqtt.c mqtt_harness.c LIBS trkd_publish)
trk_add_host_test(test_publish_mqtt_tls SOURCES test_publish_mqtt_tls.c mqtt_harness.c LIBS trkd_publish)
trk_add_host_test(test_publish_mqtt_offline SOURCES test_publish_mqtt_offline.c mqtt_harness.c LIBS trkd_publish)
trk_add_host_test(test_publish_mqtt_queue SOURCES test_publish_mqtt_queue.c LIBS trkd_publish)
trk_add_host_test(test_publish_rawrep SOURCES test_publish_rawrep.c LIBS trkd_publish)
trk_add_host_test(test_publish_pcapng SOURCES test_publish_pcapng.c LIBS trkd_pcapng)

# pcapng export read back by tshark (runs natively; the generator runs through the emulator).
add_executable(pcapng_gen pcapng_gen.c)
trk_host_target(pcapng_gen)
target_link_libraries(pcapng_gen PRIVATE trkd_pcapng)
add_test(NAME test_publish_tshark
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_tshark.sh "${TRK_TEST_EMULATOR}"
          ${CMAKE_CURRENT_BINARY_DIR}/tshark ${CMAKE_CURRENT_SOURCE_DIR}/data/tshark_expected.txt
          $<TARGET_FILE:pcapng_gen>)
set_tests_properties(test_publish_tshark PROPERTIES SKIP_RETURN_CODE 77)

# track-pcap on a two-source capture (nrf port with a fixed AP, CSV naming its APs), read by tshark.
if(TARGET track-pcap)
  add_test(NAME test_publish_track_pcap
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_tshark.sh "${TRK_TEST_EMULATOR}"
            ${CMAKE_CURRENT_BINARY_DIR}/track-pcap
            ${CMAKE_CURRENT_SOURCE_DIR}/data/two_sources.tshark_expected.txt
            $<TARGET_FILE:track-pcap> ${CMAKE_CURRENT_SOURCE_DIR}/data/two_sources.trkcap)
  set_tests_properties(test_publish_track_pcap PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME test_publish_track_pcap_cli
    COMMAND ${CMAKE_COMMAND} -DPCAP=$<TARGET_FILE:track-pcap>
            "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -DDATA=${TRK_TEST_DATA_DIR}
            -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/pcap-cli
            -P ${CMAKE_CURRENT_SOURCE_DIR}/pcap_cli_check.cmake)
endif()

# Frames written as heard (nrf, sensniff, ti through track-pcap -a): tshark shows their
# original frame version, type, security and PANs, and wall-clock packet times.
if(TARGET track-pcap)
  add_executable(asheard_gen asheard_gen.c)
  trk_host_target(asheard_gen)
  target_link_libraries(asheard_gen PRIVATE trka_static)
  add_test(NAME test_publish_pcap_as_heard
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_asheard.sh "${TRK_TEST_EMULATOR}"
            ${CMAKE_CURRENT_BINARY_DIR}/asheard
            ${CMAKE_CURRENT_SOURCE_DIR}/data/asheard.tshark_expected.txt
            $<TARGET_FILE:asheard_gen> $<TARGET_FILE:track-pcap>)
  set_tests_properties(test_publish_pcap_as_heard PROPERTIES SKIP_RETURN_CODE 77)
endif()
