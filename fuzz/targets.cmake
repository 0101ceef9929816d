# The fuzz targets and their sources, shared by fuzz/CMakeLists.txt (libFuzzer builds) and
# tests/adapters/CMakeLists.txt (plain corpus replay in ctest). Seeds: tests/adapters/corpus/<t>/.
# "sitefile" fuzzes libtrack's compiled site file loader (trk_sitefile_load()), the others
# the adapters and decoders of firmware-adapters.
set(TRKA_FUZZ_TARGETS nrf sensniff ti xbee xbee2 node candump csv mac can sitefile)
set(TRKA_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})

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
