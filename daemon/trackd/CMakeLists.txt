# trackd: the gateway daemon. Everything but main.c is the static library trkd_core, so the
# unit tests in tests/trackd link the same code.

# Uses daemon/common (document tree for the config), daemon/capture and daemon/publish,
# which daemon/CMakeLists.txt adds before this directory.
add_library(trkd_core STATIC
  log.c agg.c registry.c config.c config_tab.c config_rules.c serial.c can.c app.c budget.c emit.c notify.c stats.c
  track.c track_learn.c trackbody.c tagcal.c nodecal.c loop.c sitejson.c emitweb.c reload.c
  srcops.c appframe.c config_mqttsrc.c gwtab.c mqttsrc.c rawpub.c)
trk_host_target(trkd_core)
target_include_directories(trkd_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_core PUBLIC trkd_capture trkd_common trkd_publish trkd_pcapng trkd_learn
  trka_static trk_static PkgConfig::SERIALPORT PkgConfig::YAML PkgConfig::CJSON m)

add_executable(trackd main.c)
trk_host_target(trackd)
target_compile_definitions(trackd PRIVATE TRKD_RELEASE="${PROJECT_VERSION}")
target_link_libraries(trackd PRIVATE trkd_core)

# The key tables of docs/config.md printed from the parser's schema (not installed; the
# test trkd_cfgdoc checks the doc against it, `trkd-cfgdoc --write docs/config.md` updates it).
add_executable(trkd-cfgdoc cfgdoc.c)
trk_host_target(trkd-cfgdoc)
target_link_libraries(trkd-cfgdoc PRIVATE trkd_core)

install(TARGETS trackd RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR} COMPONENT trackd)
# The unit names /usr/sbin/trackd (the Debian package's path); another prefix gets a copy
# pointing at the installed binary.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/trackd.service _trkd_unit)
string(REPLACE "/usr/sbin/trackd" "${CMAKE_INSTALL_FULL_SBINDIR}/trackd" _trkd_unit "${_trkd_unit}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/trackd.service "${_trkd_unit}")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trackd.service DESTINATION lib/systemd/system COMPONENT trackd)
install(FILES ${PROJECT_SOURCE_DIR}/examples/trackd.yaml DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/trackd/examples
        COMPONENT trackd)
install(FILES ${PROJECT_SOURCE_DIR}/docs/trackd.md ${PROJECT_SOURCE_DIR}/docs/config.md ${PROJECT_SOURCE_DIR}/docs/learning.md
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/trackd COMPONENT trackd)
# Man pages are installed compressed (Debian policy 12.1; man reads them as they are).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/trackd.8.gz
  COMMAND gzip -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/trackd.8 > ${CMAKE_CURRENT_BINARY_DIR}/trackd.8.gz
  DEPENDS trackd.8 VERBATIM)
add_custom_target(trackd_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/trackd.8.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trackd.8.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man8 COMPONENT trackd)
# The package's configuration (a conffile in the .deb): /etc/trackd with prefix /usr.
install(FILES ${PROJECT_SOURCE_DIR}/packaging/trackd.yaml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/trackd
        COMPONENT trackd)
