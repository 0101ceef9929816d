if(TARGET trkd_capture)
  trk_add_host_test(test_capture SOURCES test_capture.c LIBS trkd_capture)
endif()
if(TARGET trkd_capture)
  trk_add_host_test(test_capline SOURCES test_capline.c LIBS trkd_capture)
  # The line codec once more without SSE2 (its hex digits one byte at a time, as on ARM).
  trk_add_host_test(test_capline_nosimd SOURCES test_capline.c ${PROJECT_SOURCE_DIR}/daemon/capture/capline.c
                    LIBS trk_static)
  target_include_directories(test_capline_nosimd PRIVATE ${PROJECT_SOURCE_DIR}/daemon/capture)
  target_compile_definitions(test_capline_nosimd PRIVATE TRK_NO_SIMD)
endif()
