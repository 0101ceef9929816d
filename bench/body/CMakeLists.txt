# Seed tables 3.1 / 3.2 on the simulated walk of tests/body/body_sim.c.
add_executable(bench_body bench_body.c ${PROJECT_SOURCE_DIR}/tests/body/body_sim.c
  ${PROJECT_SOURCE_DIR}/tests/tracker/synth_site.c)
trk_c99_target(bench_body)
target_include_directories(bench_body PRIVATE ${PROJECT_SOURCE_DIR}/tests/body)
target_link_libraries(bench_body PRIVATE trk_static m)
