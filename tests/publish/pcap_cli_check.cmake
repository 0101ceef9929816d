# track-pcap says when the input is not the adapter's (every byte skipped, no packet) and
# fails, for raw input and for a capture source. Variables: PCAP, EMULATOR (may be empty),
# DATA (tests/), OUT_DIR (scratch directory).
include(${CMAKE_CURRENT_LIST_DIR}/../cli_run.cmake)
macro(run expect_rc)
  cli_run(${PCAP} ${expect_rc} ${ARGN})
endmacro()

file(MAKE_DIRECTORY ${OUT_DIR})
run(1 -a ti -o ${OUT_DIR}/wrong.pcapng ${DATA}/adapters/data/sample.nrf.txt)
if(NOT err MATCHES "sample.nrf.txt: all 923 bytes skipped, no ti packet found: wrong adapter")
  message(FATAL_ERROR "no wrong-adapter report for raw input:\n${err}")
endif()
run(0 -a nrf -o ${OUT_DIR}/right.pcapng ${DATA}/adapters/data/sample.nrf.txt)
# a capture whose source names the wrong adapter: the source is named
file(READ ${DATA}/publish/data/two_sources.trkcap cap)
string(REPLACE "adapter=nrf" "adapter=sensniff" cap "${cap}")
file(WRITE ${OUT_DIR}/wrong.trkcap "${cap}")
run(1 -o ${OUT_DIR}/wrong2.pcapng ${OUT_DIR}/wrong.trkcap)
if(NOT err MATCHES "wrong.trkcap: source port0: all [0-9]+ bytes skipped, no sensniff packet")
  message(FATAL_ERROR "no wrong-adapter report for a capture source:\n${err}")
endif()
