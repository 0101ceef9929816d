# The tree's formatting (.clang-format, scripts/format.sh): checked once, in the native build.
if(NOT CMAKE_CROSSCOMPILING AND NOT TRK_SANITIZE)
  add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
endif()
