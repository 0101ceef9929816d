# Adapter throughput (frames/s per adapter). Prints numbers only.
add_executable(bench_adapters bench_adapters.c)
trk_host_target(bench_adapters)
target_link_libraries(bench_adapters PRIVATE trka_static)
