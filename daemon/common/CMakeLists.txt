# Host-side shared module: document tree over libyaml (file:line: key messages), site JSON
# loader, ROS occupancy map loader. Reused by trackd's config loader.
add_library(trkd_common STATIC doc.c cfgtab.c siteload.c siteload_floors.c siteload_radio.c siteload_survey.c occ.c preset.c)
trk_host_target(trkd_common)
target_include_directories(trkd_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_common PUBLIC trk_static trka_static PkgConfig::YAML m)
