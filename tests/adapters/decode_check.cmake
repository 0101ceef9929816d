# Runs track-decode on a sample capture and compares its output with the expected JSON lines
# (gpsd-style regression: a missing expected file is a failure; regenerate it with
#   track-decode -a ADAPTER data/FILE > data/FILE.jsonl
# and say why in the commit).
# Variables: DECODER, EMULATOR (may be empty), ADAPTER, INPUT, EXPECTED.
if(NOT EXISTS "${EXPECTED}")
  message(FATAL_ERROR "missing expected output ${EXPECTED}")
endif()
execute_process(COMMAND ${EMULATOR} ${DECODER} -a ${ADAPTER} ${INPUT}
                OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "track-decode exited with ${rc}")
endif()
file(READ "${EXPECTED}" want)
if(NOT out STREQUAL want)
  message(FATAL_ERROR "output differs from ${EXPECTED}:\n--- got\n${out}--- want\n${want}")
endif()
