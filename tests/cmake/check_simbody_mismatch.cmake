# The start-up library check (src/runtime/simbody_check.h): an executable started against a
# Simbody library built the other way (LD_LIBRARY_PATH outranks its run path) refuses with
# exit code 2 and names both library files; started as built, it runs.
#
# cmake -DEXE=<executable> -DEXPECTED_LIB=<the SimTKcommon it was built against>
#       -DOTHER_LIB_DIR=<folder of a SimTKcommon built the other way> -P check_simbody_mismatch.cmake
foreach(v EXE EXPECTED_LIB OTHER_LIB_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_simbody_mismatch: -D${v}= is required")
  endif()
endforeach()

execute_process(COMMAND "${EXE}" --help RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --help against its own Simbody: exit ${rc}, expected 0:\n${err}")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -E env "LD_LIBRARY_PATH=${OTHER_LIB_DIR}" "${EXE}" --help
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "${EXE} against the Simbody in ${OTHER_LIB_DIR}: exit '${rc}', expected 2 "
                      "(a refusal):\n${err}")
endif()
foreach(part "is not the one this program was built for" "${OTHER_LIB_DIR}/libSimTKcommon"
             "${EXPECTED_LIB}")
  string(FIND "${err}" "${part}" at)
  if(at LESS 0)
    message(FATAL_ERROR "the refusal does not name '${part}':\n${err}")
  endif()
endforeach()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "the refused program printed on stdout:\n${out}")
endif()
message(STATUS "refused as expected:\n${err}")
