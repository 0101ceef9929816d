# Bare-metal example (TRK_FREESTANDING with cmake/toolchain-cortex-m4.cmake): node firmware
# that links only the node encoder, without any C library (-nostdlib, not even libgcc).
add_executable(node-m4 main.c startup.c ${PROJECT_SOURCE_DIR}/firmware-adapters/src/node_enc.c)
set_target_properties(node-m4 PROPERTIES SUFFIX ".elf")
trk_c99_target(node-m4)
target_include_directories(node-m4 PRIVATE ${PROJECT_SOURCE_DIR}/firmware-adapters/include
  ${PROJECT_SOURCE_DIR}/libtrack/include)
target_compile_options(node-m4 PRIVATE -ffreestanding -Os)
target_link_options(node-m4 PRIVATE -nostdlib -T${CMAKE_CURRENT_SOURCE_DIR}/node-m4.ld
  -Wl,--gc-sections -Wl,-Map=node-m4.map)
