add_executable(track-site main.c)
trk_host_target(track-site)
target_link_libraries(track-site PRIVATE trkd_common trk_static)
install(TARGETS track-site RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT trackd)
