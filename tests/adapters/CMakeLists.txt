# firmware-adapters tests: MAC decoder, every adapter (real examples, every split, garbage),
# encoders (round trips), and the replay of the fuzz seed corpora.
trk_add_cmocka_test(test_adapters_mac SOURCES test_mac.c LIBS trka_static)
trk_add_cmocka_test(test_adapters_parsers SOURCES test_adapters.c examples.c common.c LIBS trka_static)
# Adapter-specific behaviour on altered examples; the parser driver (options, pull mode, table).
trk_add_cmocka_test(test_adapters_specific SOURCES test_specific.c examples.c common.c LIBS trka_static)
trk_add_cmocka_test(test_adapters_driver SOURCES test_driver.c examples.c common.c LIBS trka_static)
trk_add_cmocka_test(test_adapters_encoders SOURCES test_encoders.c common.c LIBS trka_static)
# Encoder contracts: every short capacity, argument and range errors, optional fields.
trk_add_cmocka_test(test_adapters_encode_limits SOURCES test_encode_limits.c LIBS trka_static)
# Parser driver API checks and malformed input per adapter (status, detail, counters).
trk_add_cmocka_test(test_adapters_parser_api SOURCES test_parser_api.c common.c LIBS trka_static)
# Each format read as its official host tool reads it (sources cited in the file).
trk_add_cmocka_test(test_adapters_host_rules SOURCES test_host_rules.c LIBS trka_static)
# Tag address text: every accepted form and the one canonical form (trka/tag.h).
trk_add_cmocka_test(test_adapters_tag SOURCES test_tag.c LIBS trka_static)
# csv ids: BLE tags, named APs, bad rows naming column and value.
trk_add_cmocka_test(test_adapters_csv_ids SOURCES test_csv_ids.c LIBS trka_static)
# The node CRC in every variant (slicing by 8, one table, and bitwise for flash-tight
# firmware), node_enc.c alone.
foreach(_v slice8:8 table:1 bitwise:0)
  string(REPLACE ":" ";" _p ${_v})
  list(GET _p 0 _n)
  list(GET _p 1 _d)
  trk_add_cmocka_test(test_adapters_node_crc_${_n} SOURCES test_node_crc.c
                      ${PROJECT_SOURCE_DIR}/firmware-adapters/src/node_enc.c)
  target_include_directories(test_adapters_node_crc_${_n} PRIVATE
    ${PROJECT_SOURCE_DIR}/firmware-adapters/include ${PROJECT_SOURCE_DIR}/libtrack/include)
  target_compile_definitions(test_adapters_node_crc_${_n} PRIVATE TRKA_NODE_CRC_TABLE=${_d})
endforeach()

# Corpus replay: each fuzz target's LLVMFuzzerTestOneInput over its seed corpus (and every
# prefix of each seed), built with the normal compiler, so it runs in every ctest and under
# TRK_SANITIZE. The seeds are in tests/adapters/corpus/<target>/ (scripts/fuzz.sh uses them).
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
foreach(t IN LISTS TRKA_FUZZ_TARGETS)
  trka_fuzz_sources(${t} _src _def)
  add_executable(fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/replay.c ${_src})
  trk_host_target(fuzz_replay_${t})
  target_compile_definitions(fuzz_replay_${t} PRIVATE ${_def})
  target_link_libraries(fuzz_replay_${t} PRIVATE trka_static trk_static)
  add_test(NAME test_adapters_fuzz_replay_${t}
           COMMAND fuzz_replay_${t} ${TRK_TEST_DATA_DIR}/adapters/corpus/${t})
endforeach()

# Generator of data/ and corpus/ (not a test; run by hand after a format change).
add_executable(gen_samples gen_samples.c)
trk_host_target(gen_samples)
target_link_libraries(gen_samples PRIVATE trka_static)

# Sample captures decoded by track-decode against their expected JSON lines.
if(TARGET track-decode)
  foreach(s nrf:sample.nrf.txt sensniff:sample.sensniff.bin sensniff:sample.sensniff-legacy.bin
            ti:sample.ti.bin xbee:sample.xbee.bin xbee2:sample.xbee2.bin node:sample.node.bin
            candump:sample.candump.log csv:sample.csv)
    string(REPLACE ":" ";" _p ${s})
    list(GET _p 0 _a)
    list(GET _p 1 _f)
    add_test(NAME test_adapters_decode_${_f}
             COMMAND ${CMAKE_COMMAND} -DDECODER=$<TARGET_FILE:track-decode>
                     "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -DADAPTER=${_a}
                     -DINPUT=${TRK_TEST_DATA_DIR}/adapters/data/${_f}
                     -DEXPECTED=${TRK_TEST_DATA_DIR}/adapters/data/${_f}.jsonl
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/decode_check.cmake)
  endforeach()
  add_test(NAME test_adapters_track_decode_cli
           COMMAND ${CMAKE_COMMAND} -DDECODER=$<TARGET_FILE:track-decode>
                   "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
                   -DDATA=${TRK_TEST_DATA_DIR}/adapters -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
endif()

# The node encoder builds for a Cortex-M4 with no C library at all: compile and link the
# example firmware with -nostdlib in every test run where arm-none-eabi-gcc is installed.
find_program(TRKA_ARM_GCC arm-none-eabi-gcc)
if(TRKA_ARM_GCC AND NOT CMAKE_CROSSCOMPILING)
  set(_ex ${PROJECT_SOURCE_DIR}/firmware-adapters/examples/node-m4)
  add_test(NAME test_adapters_node_encoder_cortex_m4
           COMMAND ${TRKA_ARM_GCC} -std=c99 -pedantic -Wall -Wextra -Werror -mcpu=cortex-m4
                   -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -ffreestanding -Os -nostdlib
                   -I${PROJECT_SOURCE_DIR}/firmware-adapters/include
                   -I${PROJECT_SOURCE_DIR}/libtrack/include -T ${_ex}/node-m4.ld
                   -Wl,--gc-sections ${_ex}/main.c ${_ex}/startup.c
                   ${PROJECT_SOURCE_DIR}/firmware-adapters/src/node_enc.c
                   -o ${CMAKE_CURRENT_BINARY_DIR}/node-m4.elf)
endif()
