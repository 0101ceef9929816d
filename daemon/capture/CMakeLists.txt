add_library(trkd_capture STATIC capture.c)
trk_host_target(trkd_capture)
target_include_directories(trkd_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_capture PUBLIC trk_static)
