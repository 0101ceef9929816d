# The fuzz targets and their sources, shared by fuzz/CMakeLists.txt (libFuzzer builds) and
# tests/adapters/CMakeLists.txt (plain corpus replay in ctest). Seeds: tests/adapters/corpus/<t>/.
# "sitefile" fuzzes libtrack's compiled site file loader (trk_sitefile_load()), the others
# the adapters and decoders of firmware-adapters.
set(TRKA_FUZZ_TARGETS nrf sensniff ti xbee xbee2 node candump csv mac can sitefile)
set(TRKA_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
# The daemon's readers of host-side input: the configuration (YAML), the capture reader and
# the socket command parser. Seeds: tests/trackd/corpus/<t>/. Their sources are daemon files
# (trkd_fuzz_sources); the corpus replay runs in tests/trackd.
set(TRKD_FUZZ_TARGETS config capture sockcmd)

function(trkd_fuzz_sources t out_src)
  set(_d ${TRKA_FUZZ_DIR}/../daemon)
  if(t STREQUAL "config")
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_config.c ${_d}/trackd/config.c ${_d}/trackd/log.c
        ${_d}/trackd/registry.c ${_d}/trackd/agg.c ${_d}/common/doc.c PARENT_SCOPE)
  elseif(t STREQUAL "capture")
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_capture.c ${_d}/capture/capture.c PARENT_SCOPE)
  else()
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_sockcmd.c ${_d}/publish/sockcmd.c PARENT_SCOPE)
  endif()
endfunction()

function(trka_fuzz_sources t out_src out_def)
  if(t STREQUAL "mac")
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_mac.c PARENT_SCOPE)
    set(${out_def} "" PARENT_SCOPE)
  elseif(t STREQUAL "sitefile")
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_sitefile.c PARENT_SCOPE)
    set(${out_def} "" PARENT_SCOPE)
  elseif(t STREQUAL "can")
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_can.c PARENT_SCOPE)
    set(${out_def} "" PARENT_SCOPE)
  else()
    set(${out_src} ${TRKA_FUZZ_DIR}/fuzz_adapter.c PARENT_SCOPE)
    set(${out_def} TRKA_FUZZ_ADAPTER="${t}" PARENT_SCOPE)
  endif()
endfunction()
