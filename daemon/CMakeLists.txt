# Host programs: trackd and the CLIs. Everything with file descriptors lives here.
# libmicrohttpd serves the live map (daemon/publish/web.c, the page in daemon/web/www).
# Each subdirectory with a CMakeLists.txt is one program or one shared host module.
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
pkg_check_modules(MHD REQUIRED IMPORTED_TARGET libmicrohttpd)

foreach(d common capture publish learn track-site track-decode track-learn trackd web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
