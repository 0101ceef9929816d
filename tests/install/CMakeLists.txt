# Packaging tests (host only): install into a staging DESTDIR, then build a consumer with
# find_package(), with pkg-config, and with add_subdirectory().
# Not in cross builds (the consumers are host programs) nor sanitizer builds (the plain
# consumers cannot link ASan-instrumented archives).
if(NOT CMAKE_CROSSCOMPILING AND NOT TRK_SANITIZE)
  add_test(NAME install_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
endif()
