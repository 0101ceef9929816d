trk_add_cmocka_test(test_tracker SOURCES test_tracker.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_baseline SOURCES test_baseline.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_start_grid SOURCES test_start_grid.c LIBS trk_static m)
# Configuration checks field by field and the entry points' argument errors.
trk_add_cmocka_test(test_tracker_cfg SOURCES test_tracker_cfg.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_v2 SOURCES test_tracker_v2.c synth_site.c LIBS trk_static m)
trk_add_cmocka_test(test_tracker_cells SOURCES test_tracker_cells.c synth_site.c LIBS trk_static m)
# The vector cost kernel against its scalar loop (reads the tracker's internal header).
trk_add_cmocka_test(test_tracker_simd SOURCES test_sse_simd.c LIBS trk_static m)
target_include_directories(test_tracker_simd PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
# The same with the optional AVX2 gather kernel compiled in (the kernel is inline in the
# header, so the test's own definition selects it; CPUs without AVX2 take the SSE2 path).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  trk_add_cmocka_test(test_tracker_simd_avx2 SOURCES test_sse_simd.c LIBS trk_static m)
  target_include_directories(test_tracker_simd_avx2 PRIVATE ${PROJECT_SOURCE_DIR}/libtrack/src/tracker)
  target_compile_definitions(test_tracker_simd_avx2 PRIVATE TRK_AVX2)
endif()
