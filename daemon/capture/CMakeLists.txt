add_library(trkd_capture STATIC capture.c csvlog.c)
trk_host_target(trkd_capture)
target_include_directories(trkd_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# trka: a CSV measurement log is read through the csv adapter itself (csvlog.c).
target_link_libraries(trkd_capture PUBLIC trk_static trka_static)
