# libFuzzer targets (clang, -DTRK_FUZZ=ON): one per adapter, plus the MAC and CAN decoders.
# scripts/fuzz.sh builds and runs them for a bounded time; the plain replay of their seed
# corpora (fuzz/corpus/<target>/) runs in every ctest via tests/adapters.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRK_FUZZ needs clang (CC=clang-14)")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)
# The library itself is instrumented for coverage feedback (fuzzer-no-link) and sanitizers.
add_library(trka_fuzz_lib STATIC ${TRKA_SOURCE_FILES})
target_include_directories(trka_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/firmware-adapters/include
  ${PROJECT_SOURCE_DIR}/libtrack/include)
target_compile_options(trka_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g)

foreach(t IN LISTS TRKA_FUZZ_TARGETS)
  trka_fuzz_sources(${t} _src _def)
  add_executable(fuzz_${t} ${_src})
  target_compile_definitions(fuzz_${t} PRIVATE ${_def})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE trka_fuzz_lib)
endforeach()
