# Every test directory with a CMakeLists.txt is added; each registers its own ctest entries.
# Tests are C99 cmocka programs (or scripts driving the real binaries).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(TRK_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# trk_add_cmocka_test(<name> SOURCES ... LIBS ...) builds one cmocka test and registers it.
function(trk_add_cmocka_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  trk_c99_target(${name})
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA ${T_LIBS})
  target_compile_definitions(${name} PRIVATE TRK_TEST_DATA_DIR="${TRK_TEST_DATA_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# trk_add_host_test(<name> SOURCES ... LIBS ...): same, for tests of host code in daemon/
# (C11 + POSIX, like the code under test).
function(trk_add_host_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  trk_host_target(${name})
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA ${T_LIBS})
  target_compile_definitions(${name} PRIVATE TRK_TEST_DATA_DIR="${TRK_TEST_DATA_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

# Script-driven tests run host programs through this prefix: empty natively, qemu-user in a
# cross build (CMAKE_CROSSCOMPILING_EMULATOR), so the same test runs the ARM binaries.
string(REPLACE ";" " " TRK_TEST_EMULATOR "${CMAKE_CROSSCOMPILING_EMULATOR}")

file(GLOB _trk_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _trk_test_dirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
