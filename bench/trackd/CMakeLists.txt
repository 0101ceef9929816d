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

# N people at 1 Hz through the real aggregator, trackers and JSON emitter, in one process
# (issue 15 item 3): CPU share of one core at real time and memory per entity.
add_executable(bench_trackd_scale bench_trackd_scale.c)
trk_host_target(bench_trackd_scale)
target_link_libraries(bench_trackd_scale PRIVATE trkd_core m)

# Raw reports of several gateways (issue 20): encode at the edges, decode and filter at the
# tracker, CPU per report and broker traffic for N people.
add_executable(bench_rawrep bench_rawrep.c)
trk_host_target(bench_rawrep)
target_link_libraries(bench_rawrep PRIVATE trkd_core)
