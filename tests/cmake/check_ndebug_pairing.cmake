# The configure-time NDEBUG pairing with Simbody (cmake/SimbodyNdebug.cmake): configuring the
# project on Debian's Simbody (built without NDEBUG) reports it, and the same configuration with
# -DNDEBUG in the flags stops with the message instead of building binaries that would crash.
# Invoked by ctest with SOURCE_DIR and WORK_DIR.
file(REMOVE_RECURSE ${WORK_DIR})
set(common -S ${SOURCE_DIR} -DSHEARER_SIMBODY=debian -DSHEARER_BUILD_TESTS=OFF
           -DSHEARER_BUILD_VIZ=OFF)
execute_process(COMMAND ${CMAKE_COMMAND} ${common} -B ${WORK_DIR}/good
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "built without NDEBUG")
  message(FATAL_ERROR "configuring on Debian's Simbody failed or did not report the pairing "
                      "(exit ${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} ${common} -B ${WORK_DIR}/bad -DCMAKE_CXX_FLAGS=-DNDEBUG
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc OR NOT err MATCHES "was built without it")
  message(FATAL_ERROR "-DNDEBUG against Debian's Simbody was not refused (exit ${rc}):\n${err}")
endif()
