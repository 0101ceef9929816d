if(TARGET trkd_capture)
  trk_add_host_test(test_capture SOURCES test_capture.c LIBS trkd_capture)
endif()
