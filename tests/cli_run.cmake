# cli_run(PROGRAM EXPECT_RC ARGS...): run PROGRAM (through ${EMULATOR}, which may be empty)
# and fail unless it exits EXPECT_RC; sets `out` and `err` in the caller. Shared by the
# command-line contract scripts (tests/adapters/cli_check.cmake, tests/publish/pcap_cli_check.cmake).
function(cli_run program expect_rc)
  execute_process(COMMAND ${EMULATOR} ${program} ${ARGN}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL expect_rc)
    get_filename_component(name ${program} NAME)
    message(FATAL_ERROR "${name} ${ARGN}: exit ${rc}, want ${expect_rc}\n${out}${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()
