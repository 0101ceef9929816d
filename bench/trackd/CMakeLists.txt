# trackd replay benchmark: frames per second, simulated hours per wall second and peak RSS
# with 100 entities tracked at once (captures from trkd-gen-capture, scenario crowd).
if(NOT TARGET trackd OR NOT TARGET trkd-gen-capture OR NOT TARGET track-site)
  return()
endif()
add_executable(bench_trackd bench_trackd.c)
trk_host_target(bench_trackd)
target_compile_definitions(bench_trackd PRIVATE
  TRKD_BENCH_TRACKD="$<TARGET_FILE:trackd>"
  TRKD_BENCH_GEN="$<TARGET_FILE:trkd-gen-capture>"
  TRKD_BENCH_SITE_TOOL="$<TARGET_FILE:track-site>"
  TRKD_BENCH_TEST_SITE="${PROJECT_SOURCE_DIR}/tests/trackd/site.json"
  TRKD_BENCH_OFFICE="${PROJECT_SOURCE_DIR}/examples/office/office.json"
  TRKD_BENCH_WORK="${CMAKE_CURRENT_BINARY_DIR}")
