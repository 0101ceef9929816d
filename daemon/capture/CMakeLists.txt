add_library(trkd_capture STATIC capline.c capture.c csvlog.c)
trk_host_target(trkd_capture)
target_include_directories(trkd_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# trka: a CSV measurement log is read through the csv adapter itself (csvlog.c).
target_link_libraries(trkd_capture PUBLIC trk_static trka_static)

# The line codec alone, for the Python tools' cffi bindings (tools/trktools/capfile.py): the
# same parser and writer as trackd's, no copy in Python.
add_library(trkd_capline SHARED capline.c)
trk_host_target(trkd_capline)
target_include_directories(trkd_capline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  $<TARGET_PROPERTY:trk_static,INTERFACE_INCLUDE_DIRECTORIES>)
