# trackd: the gateway daemon. Everything but main.c is the static library trkd_core, so the
# unit tests in tests/trackd link the same code.

# The shared host modules: daemon/common (document tree for the config) and daemon/publish
# (JSON encoding, publishers). Until their own CMakeLists are wired in by daemon/CMakeLists.txt,
# build the one file of each that trackd needs here.
if(NOT TARGET trkd_common)
  add_library(trkd_doc_local STATIC ${CMAKE_CURRENT_SOURCE_DIR}/../common/doc.c)
  trk_host_target(trkd_doc_local)
  target_include_directories(trkd_doc_local PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../common)
  target_link_libraries(trkd_doc_local PUBLIC trk_static PkgConfig::YAML)
  set(TRKD_COMMON_LIB trkd_doc_local)
else()
  set(TRKD_COMMON_LIB trkd_common)
endif()
if(NOT TARGET trkd_publish)
  add_library(trkd_json_local STATIC ${CMAKE_CURRENT_SOURCE_DIR}/../publish/json.c)
  trk_host_target(trkd_json_local)
  target_include_directories(trkd_json_local PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../publish)
  target_link_libraries(trkd_json_local PUBLIC trk_static PkgConfig::CJSON m)
  set(TRKD_PUBLISH_LIB trkd_json_local)
else()
  set(TRKD_PUBLISH_LIB trkd_publish)
endif()

add_library(trkd_core STATIC
  log.c agg.c registry.c config.c serial.c can.c app.c emit.c track.c loop.c)
trk_host_target(trkd_core)
target_include_directories(trkd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_core PUBLIC trkd_capture ${TRKD_COMMON_LIB} ${TRKD_PUBLISH_LIB}
  trka_static trk_static PkgConfig::SERIALPORT PkgConfig::YAML PkgConfig::CJSON m)

add_executable(trackd main.c)
trk_host_target(trackd)
target_compile_definitions(trackd PRIVATE TRKD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(trackd PRIVATE trkd_core)

install(TARGETS trackd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
install(FILES trackd.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/examples/trackd.yaml DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
install(FILES trackd.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
