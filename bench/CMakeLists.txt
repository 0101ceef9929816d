# Benchmarks: programs that print numbers (never timing assertions). `make bench` runs them
# through scripts/bench.sh. Each subdirectory with a CMakeLists.txt adds its own programs.
file(GLOB _trk_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _trk_bench_dirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
