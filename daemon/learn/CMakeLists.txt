# trackd's learning module (collect, self-calibrate, re-learn, validate, switch, write safely).
find_package(Threads REQUIRED)
add_library(trkd_learn STATIC relearn.c relearn_job.c split.c atomic_file.c autozones.c resume.c)
trk_host_target(trkd_learn)
target_include_directories(trkd_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trkd_learn PUBLIC trkd_common trk_static trka_static Threads::Threads m)
