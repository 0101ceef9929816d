# Tracker component: measurement handling, baselines, robust start, Viterbi tracker.
list(APPEND TRK_LIB_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/meas.c
  ${CMAKE_CURRENT_LIST_DIR}/pairs.c
  ${CMAKE_CURRENT_LIST_DIR}/readings.c
  ${CMAKE_CURRENT_LIST_DIR}/baseline.c
  ${CMAKE_CURRENT_LIST_DIR}/select.c
  ${CMAKE_CURRENT_LIST_DIR}/scratch.c
  ${CMAKE_CURRENT_LIST_DIR}/start.c
  ${CMAKE_CURRENT_LIST_DIR}/cost.c
  ${CMAKE_CURRENT_LIST_DIR}/output.c
  ${CMAKE_CURRENT_LIST_DIR}/expand.c
  ${CMAKE_CURRENT_LIST_DIR}/tracker.c
  ${CMAKE_CURRENT_LIST_DIR}/tracker_mem.c
  ${CMAKE_CURRENT_LIST_DIR}/abi.c
)
