# Learning component: histogram self-calibration, unsupervised radio map learning, learned
# site files with provenance (seed ch. 4). Owner: learning engineer.
list(APPEND TRK_LIB_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/hist.c
  ${CMAKE_CURRENT_LIST_DIR}/calib.c
  ${CMAKE_CURRENT_LIST_DIR}/devcal.c
  ${CMAKE_CURRENT_LIST_DIR}/n2n.c
  ${CMAKE_CURRENT_LIST_DIR}/learn.c
  ${CMAKE_CURRENT_LIST_DIR}/zones.c
  ${CMAKE_CURRENT_LIST_DIR}/prov.c
)
