# Body component: several tags per person and body-shadowing compensation (seed ch. 3).
list(APPEND TRK_LIB_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/body.c
  ${CMAKE_CURRENT_LIST_DIR}/comp.c
  ${CMAKE_CURRENT_LIST_DIR}/geom.c
  ${CMAKE_CURRENT_LIST_DIR}/fine.c
  ${CMAKE_CURRENT_LIST_DIR}/table.c
  ${CMAKE_CURRENT_LIST_DIR}/table_csv.c
)
