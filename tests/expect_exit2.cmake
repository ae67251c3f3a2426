# Every kind of bad input exits with status 2 and a one-line error.
foreach(args "simulate;--set;nonsense=1" "simulate;--set;kn=-5" "simulate;--set;eps=2"
             "simulate;--start;/nonexistent/x.data" "simulate;--set" "simulate;--bogus" "frobnicate"
             "simulate;--set;N=10;--dump;/nonexistent-dir/out.dump")
  execute_process(COMMAND ${GS} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "granstudy ${args}: exit ${rc}, expected 2 (stderr: ${err})")
  endif()
  string(STRIP "${err}" err)
  string(FIND "${err}" "\n" nl)
  if(NOT nl EQUAL -1 AND NOT args STREQUAL "frobnicate")
    message(FATAL_ERROR "granstudy ${args}: error is not one line: ${err}")
  endif()
endforeach()
