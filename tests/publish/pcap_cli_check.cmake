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
# --site maps a CSV log's AP names (tests/site/data/ap_names.json); unknown names are bad rows
file(WRITE ${OUT_DIR}/named.csv "t,ap,tag,rssi\n1700000000,kitchen,0x1,-50\n1700000001,hall-north,0x1,-51\n")
run(0 -a csv --site ${DATA}/site/data/ap_names.json -o ${OUT_DIR}/named.pcapng ${OUT_DIR}/named.csv)
if(NOT err MATCHES "2 frames written, 0 bad packets")
  message(FATAL_ERROR "named APs not accepted:\n${err}")
endif()
run(1 -a csv -o ${OUT_DIR}/unnamed.pcapng ${OUT_DIR}/named.csv)
if(NOT err MATCHES "column 2 \\(ap\\): 'kitchen'")
  message(FATAL_ERROR "an AP name without --site is not reported:\n${err}")
endif()
