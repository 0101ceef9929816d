# Installation of libtrack (+ adapters) with a CMake package config and pkg-config files.
# Daemon parts (trackd, systemd unit, example config) are installed by daemon/CMakeLists.txt.
include(CMakePackageConfigHelpers)

set(_trk_targets trk_static trk_shared)
if(TARGET trka_static)
  list(APPEND _trk_targets trka_static trka_shared)
endif()
# Components (the Debian packages of TrkPackage.cmake): lib = the shared libraries, dev = the rest.
install(TARGETS ${_trk_targets} EXPORT trkTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT lib NAMELINK_COMPONENT dev
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT lib
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libtrack/include/trk DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
if(TARGET trka_static)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware-adapters/include/trka DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT dev)
endif()

set(TRK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/libtrack)
install(EXPORT trkTargets NAMESPACE trk:: DESTINATION ${TRK_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/libtrackConfig.cmake.in
  ${PROJECT_BINARY_DIR}/libtrackConfig.cmake INSTALL_DESTINATION ${TRK_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/libtrackConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/libtrackConfig.cmake ${PROJECT_BINARY_DIR}/libtrackConfigVersion.cmake
  DESTINATION ${TRK_CMAKE_DIR} COMPONENT dev)

# pkg-config files locate the prefix from their own directory (${pcfiledir}).
file(RELATIVE_PATH TRK_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/libtrack.pc.in ${PROJECT_BINARY_DIR}/libtrack.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/libtrack.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
if(TARGET trka_static)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/libtrka.pc.in ${PROJECT_BINARY_DIR}/libtrka.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/libtrka.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endif()
