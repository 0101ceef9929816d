# A minimal program using libtrack the two ways a downstream project can:
#   cmake -S examples/consumer -B b -DTRK_CONSUME=package   (after cmake --install; find_package)
#   cmake -S examples/consumer -B b -DTRK_CONSUME=subdir -DTRK_SOURCE_DIR=/path/to/libtrack
cmake_minimum_required(VERSION 3.20)
project(trk_consumer LANGUAGES C)
set(TRK_CONSUME package CACHE STRING "package | subdir")
if(TRK_CONSUME STREQUAL "subdir")
  add_subdirectory(${TRK_SOURCE_DIR} libtrack)
else()
  find_package(libtrack 0.1 REQUIRED CONFIG)
endif()
add_executable(trk_consumer main.c)
set_target_properties(trk_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
# One name for both: the source tree defines the alias the package exports.
target_link_libraries(trk_consumer PRIVATE trk::trk_static)
