# deb_package: `make deb` end to end for this build's target (native, or aarch64/armhf with
# the installed trackd run under qemu-user). Not in sanitizer builds: the package is a
# release build of its own, and the ASan run would only build it once more.
if(NOT TRK_SANITIZE AND TRK_BUILD_DAEMON)
  if(CMAKE_CROSSCOMPILING)
    if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
      set(_arch aarch64)
      set(_debarch arm64)
    else()
      set(_arch armhf)
      set(_debarch armhf)
    endif()
  else()
    set(_arch native)
    execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _debarch OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  add_test(NAME deb_package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work
            ${_arch} ${_debarch} ${CMAKE_CROSSCOMPILING_EMULATOR})
  set_tests_properties(deb_package PROPERTIES TIMEOUT 900 RUN_SERIAL ON)
endif()
