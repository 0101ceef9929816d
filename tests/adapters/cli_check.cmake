# track-decode's command-line contract: exit codes, --list, --help, and bad packets reported
# with their byte offset. Variables: DECODER, EMULATOR (may be empty), DATA (tests/adapters),
# OUT_DIR (scratch directory).
include(${CMAKE_CURRENT_LIST_DIR}/../cli_run.cmake)
macro(run expect_rc)
  cli_run(${DECODER} ${expect_rc} ${ARGN})
endmacro()

run(0 --list)
foreach(a nrf sensniff ti xbee xbee2 node candump csv)
  if(NOT out MATCHES "(^|\n)${a} ")
    message(FATAL_ERROR "--list lacks ${a}:\n${out}")
  endif()
endforeach()
run(0 --help)
if(NOT out MATCHES "usage: track-decode")
  message(FATAL_ERROR "--help prints no usage")
endif()
run(2)
run(2 -a nosuch ${DATA}/data/sample.csv)
run(2 -a csv --bogus)
run(3 -a csv ${DATA}/data/does-not-exist)
# a bad row is reported with its byte offset and makes the exit status 1; the rest decodes
file(WRITE ${OUT_DIR}/bad.csv "t,ap,tag,rssi\n1,2,0x1,-50\n1,2,zz,-3\n3,4,0x2,-60\n")
run(1 -a csv ${OUT_DIR}/bad.csv)
if(NOT err MATCHES "offset 26: bad csv packet \\(malformed input\\): column 3 \\(tag\\): 'zz'")
  message(FATAL_ERROR "no offset in the error report:\n${err}")
endif()
if(NOT out MATCHES "\"frames_good\":2,\"frames_bad\":1")
  message(FATAL_ERROR "unexpected counters:\n${out}")
endif()
run(0 -a csv -q --ap 9 ${DATA}/data/sample.csv)
# the wrong adapter: every byte skipped, no packet: said on stderr, exit status 1
run(1 -a ti ${DATA}/data/sample.nrf.txt)
if(NOT err MATCHES "all 923 bytes skipped, no ti packet found: wrong adapter" OR
   NOT out MATCHES "frames_good.:0,.frames_bad.:0,.frames_ignored.:0,.bytes_skipped.:923")
  message(FATAL_ERROR "no wrong-adapter report or unexpected counters:\n${err}${out}")
endif()
# an empty input is not the wrong adapter
file(WRITE ${OUT_DIR}/empty.bin "")
run(0 -a ti ${OUT_DIR}/empty.bin)
# BLE tags in a CSV (six octets or 12 hex digits) print in their canonical form; a row
# missing a value names the column
file(WRITE ${OUT_DIR}/ble.csv "t,ap,tag,rssi\n1,2,AA:BB:CC:DD:EE:FF,-50\n2,2,aabbccddee01,-51\n3,,0x1,-52\n")
run(1 -a csv ${OUT_DIR}/ble.csv)
if(NOT out MATCHES "\"tag\":\"aa:bb:cc:dd:ee:ff\",\"tag_mode\":48.*\"tag\":\"aa:bb:cc:dd:ee:01\"" OR
   NOT err MATCHES "no value in column ap")
  message(FATAL_ERROR "BLE tags or the missing column:\n${out}${err}")
endif()
# --site: a CSV log may name its APs as the site JSON does (tests/site/data/ap_names.json:
# hall-north = 12, kitchen = 14); a name the site does not know is a bad row naming it
file(WRITE ${OUT_DIR}/named.csv "t,ap,tag,rssi\n1,kitchen,0x1,-50\n2,hall-north,0x1,-51\n3,attic,0x1,-52\n")
run(1 -a csv --site ${DATA}/../site/data/ap_names.json ${OUT_DIR}/named.csv)
if(NOT out MATCHES "\"ap\":14,.*\"ap\":12," OR NOT err MATCHES "column 2 \\(ap\\): 'attic'")
  message(FATAL_ERROR "AP names not mapped:\n${out}${err}")
endif()
run(2 -a csv --site ${DATA}/../site/data/bad_ap_name.json ${OUT_DIR}/named.csv)
if(NOT err MATCHES "duplicate AP name 'kitchen'")
  message(FATAL_ERROR "bad site not reported:\n${err}")
endif()
