# track-learn: learn room offsets from a measurement log or a capture, write a learned site.
if(NOT TARGET trka_static OR NOT TARGET trkd_capture OR NOT TARGET trkd_learn)
  return()
endif()
add_executable(track-learn main.c input.c n2n.c)
trk_host_target(track-learn)
target_link_libraries(track-learn PRIVATE trkd_learn trkd_capture trkd_common trka_static trk_static m)
install(TARGETS track-learn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT trackd)
