# Debian packages with CPack (`make deb`, scripts/deb.sh; docs/trackd.md "Installing the
# Debian package"). Three packages from the install rules' components:
#   trackd        trackd, the CLIs, the systemd unit (enabled, not started), the conffile
#                 /etc/trackd/trackd.yaml, the live map's page, the man page, the docs
#   libtrack0     the shared libraries (libtrack.so.0, libtrka.so.0)
#   libtrack-dev  headers, static libraries, the .so links, pkg-config and CMake files
# The architecture follows the target: native (dpkg), or arm64 / armhf with the toolchain
# files of cmake/. Configure with -DCMAKE_INSTALL_PREFIX=/usr (scripts/deb.sh does).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME trackd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(TRK_DEB_MAINTAINER "libtrack maintainers <trackd@localhost>" CACHE STRING
    "Maintainer field of the Debian packages (scripts/deb.sh sets it from TRK_DEB_MAINTAINER, DEBFULLNAME/DEBEMAIL or git)")
set(CPACK_PACKAGE_CONTACT "${TRK_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL trackd lib dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
# shlibs and the ldconfig trigger for libtrack0 (from the libraries' SONAME).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")

if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(_trk_deb_arch arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(_trk_deb_arch armhf)
  else()
    message(FATAL_ERROR "TrkPackage: no Debian architecture for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
else()
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _trk_deb_arch
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _trk_deb_arch)
    set(_trk_deb_arch amd64)
  endif()
endif()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_trk_deb_arch})

set(CPACK_DEBIAN_TRACKD_PACKAGE_NAME trackd)
set(CPACK_DEBIAN_TRACKD_PACKAGE_DEPENDS
    "libc6 (>= 2.34), libserialport0, libmosquitto1, libyaml-0-2, libcjson1 (>= 1.7.10), libmicrohttpd12, adduser")
# First line: the summary; the rest: the long description.
set(CPACK_COMPONENT_TRACKD_DESCRIPTION "indoor location tracking gateway daemon
trackd reads BLE/802.15.4 sniffers and ceiling nodes (serial, CAN), tracks
people and assets on a compiled site with libtrack's Viterbi tracker, and
publishes the positions as JSON lines, on a local socket, over MQTT and as a
live map in the browser.")
set(CPACK_DEBIAN_TRACKD_PACKAGE_CONTROL_EXTRA
    "${PROJECT_SOURCE_DIR}/packaging/deb/conffiles;${PROJECT_SOURCE_DIR}/packaging/deb/postinst;${PROJECT_SOURCE_DIR}/packaging/deb/prerm;${PROJECT_SOURCE_DIR}/packaging/deb/postrm")

set(CPACK_DEBIAN_LIB_PACKAGE_NAME libtrack0)
set(CPACK_DEBIAN_LIB_PACKAGE_SECTION libs)
set(CPACK_DEBIAN_LIB_PACKAGE_DEPENDS "libc6 (>= 2.34)")
set(CPACK_DEBIAN_LIB_PACKAGE_CONTROL_EXTRA "${PROJECT_SOURCE_DIR}/packaging/deb/lib/triggers")
set(CPACK_COMPONENT_LIB_DESCRIPTION "indoor location tracking library (shared)
libtrack: the Viterbi tracker, site and radio map tables;
libtrka: the sniffer adapters.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libtrack-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libtrack0 (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_DEV_DESCRIPTION "indoor location tracking library (development files)
Headers, static libraries, pkg-config (libtrack, libtrka) and CMake
package files.")

include(CPack)
