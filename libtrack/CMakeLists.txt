# libtrack: C99, no I/O, no heap after init. Sources are listed per component so each
# component (site, tracker, body, learn) owns its own block.
set(TRK_LIB_SOURCES
  src/status.c
)
# Component source lists (each file appends to TRK_LIB_SOURCES).
file(GLOB TRK_COMPONENT_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/sources.cmake)
foreach(f IN LISTS TRK_COMPONENT_LISTS)
  include(${f})
endforeach()

# One object library, two artefacts: libtrack.a (firmware, static linking) and libtrack.so
# (trackd, Python bindings through cffi).
add_library(trk_objects OBJECT ${TRK_LIB_SOURCES})
trk_c99_target(trk_objects)
target_include_directories(trk_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(trk_static STATIC $<TARGET_OBJECTS:trk_objects>)
set_target_properties(trk_static PROPERTIES OUTPUT_NAME track)
target_include_directories(trk_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(NOT TRK_FREESTANDING)
  target_link_libraries(trk_static PUBLIC m)
endif()
# The same names as the installed package exports (trk::trk_static, trk::trk_shared), so a
# consumer links one name whether it uses the source tree or the installed package.
add_library(trk::trk_static ALIAS trk_static)

if(NOT TRK_FREESTANDING)
  add_library(trk_shared SHARED $<TARGET_OBJECTS:trk_objects>)
  set_target_properties(trk_shared PROPERTIES OUTPUT_NAME track
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(trk_shared PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(trk_shared PUBLIC m)
  add_library(trk::trk_shared ALIAS trk_shared)
endif()

