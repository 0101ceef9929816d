# Site model, grid, radio maps, reachability, compiled site file (owner: site engineer).
list(APPEND TRK_LIB_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/geom.c
  ${CMAKE_CURRENT_LIST_DIR}/plan.c
  ${CMAKE_CURRENT_LIST_DIR}/radio.c
  ${CMAKE_CURRENT_LIST_DIR}/dpath.c
  ${CMAKE_CURRENT_LIST_DIR}/survey.c
  ${CMAKE_CURRENT_LIST_DIR}/grid.c
  ${CMAKE_CURRENT_LIST_DIR}/reach.c
  ${CMAKE_CURRENT_LIST_DIR}/connect.c
  ${CMAKE_CURRENT_LIST_DIR}/compile.c
  ${CMAKE_CURRENT_LIST_DIR}/site_query.c
  ${CMAKE_CURRENT_LIST_DIR}/sitefile.c
)
