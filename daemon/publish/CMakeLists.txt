# Publishers of trackd (JSON encoding, stdout, local socket, MQTT, the live map over HTTP)
# and the pcapng writer.
# Two libraries so a CLI that only writes pcapng does not pull in libmosquitto. trkd_pcapng
# uses the adapters' FCS (trka_crc16_kermit).
add_library(trkd_publish STATIC publog.c json.c rawrep.c sink.c recfile.c out.c sockcmd.c sock.c mqtt.c mqtt_entity.c mqtt_ha.c mqtt_queue.c
  websse.c webaps.c webpage.c web.c publish.c)
trk_host_target(trkd_publish)
# loglevel.h (header only): the daemon's one set of log levels.
target_include_directories(trkd_publish PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/daemon/common)
# The live map's page: found next to the program when installed, else in this source tree.
target_compile_definitions(trkd_publish PRIVATE TRKD_RELEASE="${PROJECT_VERSION}"
  TRKD_WEB_SRC_DIR="${PROJECT_SOURCE_DIR}/daemon/web/www"
  TRKD_WEB_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/trackd/www")
target_link_libraries(trkd_publish PUBLIC trk_static trka_static PkgConfig::CJSON PkgConfig::MOSQUITTO
  PkgConfig::MHD m)

add_library(trkd_pcapng STATIC pcapng.c)
trk_host_target(trkd_pcapng)
target_include_directories(trkd_pcapng PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/firmware-adapters/include)
target_link_libraries(trkd_pcapng PUBLIC trka_static trk_static)

# track-pcap: captures or raw adapter input to pcapng.
add_executable(track-pcap track-pcap.c)
trk_host_target(track-pcap)
target_link_libraries(track-pcap PRIVATE trkd_pcapng trkd_capture trkd_common trka_static trk_static)
install(TARGETS track-pcap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT trackd)
