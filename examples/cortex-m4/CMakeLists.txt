# Cortex-M4 only: the tracker firmware linked with section garbage collection, for the
# footprint of the site loader + tracker alone (scripts/fw-size.sh). Not run.
add_executable(trk_tracker_fw tracker_fw.c board.c)
trk_c99_target(trk_tracker_fw)
target_link_libraries(trk_tracker_fw PRIVATE trk_static)
target_link_options(trk_tracker_fw PRIVATE --specs=nano.specs --specs=nosys.specs -nostartfiles
  -Wl,--gc-sections -Wl,-e,trk_fw_main -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/trk_tracker_fw.map)
target_link_libraries(trk_tracker_fw PRIVATE m)
set_target_properties(trk_tracker_fw PROPERTIES SUFFIX ".elf")
