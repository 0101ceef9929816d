# trackd: the gateway daemon. Everything but main.c is the static library trkd_core, so the
# unit tests in tests/trackd link the same code.

# Uses daemon/common (document tree for the config), daemon/capture and daemon/publish,
# which daemon/CMakeLists.txt adds before this directory.
add_library(trkd_core STATIC
  log.c agg.c registry.c config.c config_calib.c serial.c can.c app.c budget.c emit.c notify.c stats.c
  track.c trackbody.c tagcal.c nodecal.c loop.c)
trk_host_target(trkd_core)
target_include_directories(trkd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_core PUBLIC trkd_capture trkd_common trkd_publish trkd_pcapng trkd_learn
  trka_static trk_static PkgConfig::SERIALPORT PkgConfig::YAML PkgConfig::CJSON m)

add_executable(trackd main.c)
trk_host_target(trackd)
target_compile_definitions(trackd PRIVATE TRKD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(trackd PRIVATE trkd_core)

install(TARGETS trackd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
# The unit names /usr/sbin/trackd (the Debian package's path); another prefix gets a copy
# pointing at the installed binary.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/trackd.service _trkd_unit)
string(REPLACE "/usr/sbin/trackd" "${CMAKE_INSTALL_FULL_SBINDIR}/trackd" _trkd_unit "${_trkd_unit}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/trackd.service "${_trkd_unit}")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trackd.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/examples/trackd.yaml DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/trackd/examples)
install(FILES ${PROJECT_SOURCE_DIR}/docs/trackd.md ${PROJECT_SOURCE_DIR}/docs/config.md ${PROJECT_SOURCE_DIR}/docs/learning.md
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/trackd)
install(FILES trackd.8 DESTINATION ${CMAKE_INSTALL_MANDIR}/man8)
