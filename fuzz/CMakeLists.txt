# libFuzzer targets (clang, -DTRK_FUZZ=ON): one per adapter, plus the MAC and CAN decoders
# and libtrack's compiled site file loader.
# scripts/fuzz.sh builds and runs them for a bounded time; the plain replay of their seed
# corpora (tests/adapters/corpus/<target>/) runs in every ctest via tests/adapters.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRK_FUZZ needs clang (CC=clang-14)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
# The library itself is instrumented for coverage feedback (fuzzer-no-link) and sanitizers.
add_library(trka_fuzz_lib STATIC ${TRKA_SOURCE_FILES})
target_include_directories(trka_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/firmware-adapters/include
  ${PROJECT_SOURCE_DIR}/libtrack/include)
target_compile_options(trka_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
# libtrack likewise, for the site file target: its component source lists, as libtrack/ reads
# them (each sources.cmake appends absolute paths to TRK_LIB_SOURCES).
set(TRK_LIB_SOURCES ${PROJECT_SOURCE_DIR}/libtrack/src/status.c)
file(GLOB _trk_lists ${PROJECT_SOURCE_DIR}/libtrack/src/*/sources.cmake)
foreach(f IN LISTS _trk_lists)
  include(${f})
endforeach()
add_library(trk_fuzz_lib STATIC ${TRK_LIB_SOURCES})
target_include_directories(trk_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/libtrack/include)
target_compile_options(trk_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)
target_link_libraries(trk_fuzz_lib PUBLIC m)

foreach(t IN LISTS TRKA_FUZZ_TARGETS)
  trka_fuzz_sources(${t} _src _def)
  add_executable(fuzz_${t} ${_src})
  target_compile_definitions(fuzz_${t} PRIVATE ${_def})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE trka_fuzz_lib trk_fuzz_lib)
endforeach()

# The daemon's readers (fuzz/targets.cmake TRKD_FUZZ_TARGETS), compiled from their sources
# with the same instrumentation; the config reader needs libyaml.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_YAML REQUIRED IMPORTED_TARGET yaml-0.1)
foreach(t IN LISTS TRKD_FUZZ_TARGETS)
  trkd_fuzz_sources(${t} _src)
  add_executable(fuzz_${t} ${_src})
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/daemon/trackd
    ${PROJECT_SOURCE_DIR}/daemon/common ${PROJECT_SOURCE_DIR}/daemon/capture ${PROJECT_SOURCE_DIR}/daemon/publish)
  target_compile_definitions(fuzz_${t} PRIVATE _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE trka_fuzz_lib trk_fuzz_lib PkgConfig::FUZZ_YAML m)
endforeach()
