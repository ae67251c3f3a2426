# scene writes a LAMMPS data file; simulate --start runs from it and dumps
# the result with full precision.
execute_process(COMMAND ${GS} scene --set N=50 --set Lx=4 --set Ly=4 --set phi_i=0.3 --out ${DIR}/start.data
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scene failed: ${rc}")
endif()
execute_process(COMMAND ${GS} simulate --start ${DIR}/start.data --set ke_stop=1e-5 --set bulk_bottom=1
                        --set bulk_top=0.5 --quiet --dump ${DIR}/start.dump
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate --start failed: ${rc}\n${out}")
endif()
string(FIND "${out}" "50 mobile" found)
if(found EQUAL -1)
  message(FATAL_ERROR "N did not come from the start file:\n${out}")
endif()
file(STRINGS ${DIR}/start.dump lines)
list(GET lines 9 first_atom)
string(REGEX MATCHALL "[^ ]+" fields "${first_atom}")
list(GET fields 4 z)
string(LENGTH "${z}" zlen)
if(zlen LESS 12)
  message(FATAL_ERROR "dump is not full precision: ${first_atom}")
endif()
