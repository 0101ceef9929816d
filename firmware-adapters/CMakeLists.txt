# firmware-adapters: C99 streaming parsers (no I/O, no heap) -> libtrka.a / libtrka.so.
# node_enc.c (the node-protocol encoder) needs no libc at all: firmware links it alone.
set(TRKA_SOURCES
  src/parser.c
  src/text.c
  src/mac.c
  src/nrf.c
  src/sensniff.c
  src/ti.c
  src/xbee.c
  src/node.c
  src/node_enc.c
  src/can.c
  src/candump.c
  src/csv.c
  src/tag.c
  src/encode.c
  src/start.c
)

# Absolute paths for fuzz/ (instrumented rebuild of the same sources).
list(TRANSFORM TRKA_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE _trka_abs)
set(TRKA_SOURCE_FILES ${_trka_abs} PARENT_SCOPE)

add_library(trka_objects OBJECT ${TRKA_SOURCES})
trk_c99_target(trka_objects)
target_include_directories(trka_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Only the header trk/status.h is needed from libtrack.
target_include_directories(trka_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libtrack/include>)

add_library(trka_static STATIC $<TARGET_OBJECTS:trka_objects>)
set_target_properties(trka_static PROPERTIES OUTPUT_NAME trka)
target_include_directories(trka_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Public headers include trk/status.h; nothing of libtrack is linked (the adapters do not call
# it), so libtrka works alone on a node and does not break when libtrack does.
target_include_directories(trka_static PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libtrack/include>)
add_library(trk::trka_static ALIAS trka_static)  # as exported (cmake/TrkInstall.cmake)

if(NOT TRK_FREESTANDING)
  add_library(trka_shared SHARED $<TARGET_OBJECTS:trka_objects>)
  set_target_properties(trka_shared PROPERTIES OUTPUT_NAME trka
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(trka_shared PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(trka_shared PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libtrack/include>)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
    target_link_options(trka_shared PRIVATE
      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/libtrka.map)
    set_target_properties(trka_shared PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libtrka.map)
  endif()
  add_library(trk::trka_shared ALIAS trka_shared)
endif()

# Bare-metal example: node firmware that links only node_enc.c, with -nostdlib.
if(TRK_FREESTANDING AND CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "arm")
  add_subdirectory(examples/node-m4)
endif()
