# Site compile benchmark (host program; needs the daemon layer's JSON loader).
if(TARGET trkd_common)
  add_executable(bench_site bench_site.c)
  trk_host_target(bench_site)
  target_compile_definitions(bench_site PRIVATE
    TRK_BENCH_OFFICE="${PROJECT_SOURCE_DIR}/examples/office/office.json")
  target_link_libraries(bench_site PRIVATE trkd_common trk_static)
endif()
