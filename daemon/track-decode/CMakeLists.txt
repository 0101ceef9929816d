# track-decode: decode a capture with a named adapter into JSON lines (docs/adapters.md).
add_executable(track-decode track-decode.c)
trk_host_target(track-decode)
target_link_libraries(track-decode PRIVATE trkd_common trka_static trk_static PkgConfig::CJSON)
install(TARGETS track-decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT trackd)
