# Compiler settings shared by every target of the project.
#
# trk_c99_target(<target>) gives a target of the C99 layers (libtrack, firmware-adapters, their
# tests) the strict flags: -std=c99 -pedantic -Wall -Wextra (+ -Werror with TRK_STRICT).
# The daemon may use C11/POSIX where a platform API needs it and calls trk_host_target().

set(CMAKE_C_EXTENSIONS OFF)
# Position-independent code for the shared library and cffi; bare-metal builds do not want it.
if(NOT TRK_FREESTANDING)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(TRK_WARN_FLAGS -Wall -Wextra -pedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
    -Wpointer-arith -Wcast-qual -Wformat=2 -Wundef -Wvla)
if(TRK_STRICT)
  list(APPEND TRK_WARN_FLAGS -Werror)
endif()

if(TRK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TRK_COVERAGE)
  add_compile_options(--coverage -O0 -g)
  add_link_options(--coverage)
endif()

function(trk_c99_target tgt)
  set_target_properties(${tgt} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${tgt} PRIVATE ${TRK_WARN_FLAGS})
endfunction()

function(trk_host_target tgt)
  # Host programs: C11 for the POSIX/Linux APIs they need, same warnings.
  set_target_properties(${tgt} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_definitions(${tgt} PRIVATE _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
  target_compile_options(${tgt} PRIVATE ${TRK_WARN_FLAGS})
endfunction()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
