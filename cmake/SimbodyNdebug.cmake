# Finds out whether the Simbody found by find_package(Simbody) was compiled with NDEBUG, and
# sets SHEARER_SIMBODY_NDEBUG to match. Simbody's State classes have members that exist only
# without NDEBUG (docs/pitfalls.md #1), so a program compiled the other way crashes in
# realizeTopology(). Two marks in the library file tell, and they must agree:
#   - the build's own label, "debug" or "release", as SimTK_about_SimTKcommon("debug") gives
#     it (a probe program, cmake/simbody_ndebug_probe.cpp, run at configure time);
#   - CacheEntryInfo::recordPrerequisiteVersions, a function Simbody defines only without
#     NDEBUG, in the dynamic symbol table.
# A library that shows neither, or the two disagreeing, stops the configuration with a
# message, never a crash at run time.

set(_shearer_lib "")
get_target_property(_shearer_configs SimTKcommon IMPORTED_CONFIGURATIONS)
foreach(_cfg ${_shearer_configs} NOCONFIG)
  get_target_property(_loc SimTKcommon IMPORTED_LOCATION_${_cfg})
  if(_loc AND EXISTS "${_loc}")
    set(_shearer_lib "${_loc}")
    break()
  endif()
endforeach()
if(NOT _shearer_lib)
  message(FATAL_ERROR "Cannot find the SimTKcommon library file of the Simbody in "
                      "${Simbody_DIR} to check its NDEBUG setting")
endif()

try_run(_shearer_probe_run _shearer_probe_compile "${CMAKE_BINARY_DIR}/simbody_ndebug_probe"
        "${CMAKE_CURRENT_LIST_DIR}/simbody_ndebug_probe.cpp"
        LINK_LIBRARIES SimTKcommon
        COMPILE_OUTPUT_VARIABLE _shearer_probe_log
        RUN_OUTPUT_VARIABLE _shearer_label)
if(NOT _shearer_probe_compile OR NOT _shearer_probe_run EQUAL 0)
  message(FATAL_ERROR "Cannot build or run a probe against ${_shearer_lib} to read its NDEBUG "
                      "setting:\n${_shearer_probe_log}")
endif()
file(STRINGS "${_shearer_lib}" _shearer_symbol REGEX "recordPrerequisiteVersions"
     LIMIT_COUNT 1)
if(_shearer_label MATCHES "release")
  set(_shearer_label_ndebug ON)
elseif(_shearer_label MATCHES "debug")
  set(_shearer_label_ndebug OFF)
else()
  message(FATAL_ERROR "${_shearer_lib} says debug='${_shearer_label}': cannot tell whether "
                      "this Simbody was built with NDEBUG")
endif()
if(_shearer_symbol)
  set(_shearer_symbol_ndebug OFF)
else()
  set(_shearer_symbol_ndebug ON)
endif()
if(NOT _shearer_label_ndebug STREQUAL _shearer_symbol_ndebug)
  message(FATAL_ERROR "${_shearer_lib}: its label says NDEBUG=${_shearer_label_ndebug} but "
                      "its debug-only symbols say NDEBUG=${_shearer_symbol_ndebug}; the "
                      "headers and the library may come from different builds")
endif()
set(SHEARER_SIMBODY_NDEBUG ${_shearer_label_ndebug})
# What the start-up check (src/runtime/simbody_check.h) compares the loaded library with.
set(SHEARER_SIMBODY_LIBRARY "${_shearer_lib}")
if(SHEARER_SIMBODY_NDEBUG)
  set(SHEARER_SIMBODY_LABEL release)
else()
  set(SHEARER_SIMBODY_LABEL debug)
endif()
if(SHEARER_SIMBODY_NDEBUG)
  message(STATUS "Simbody ${Simbody_VERSION} in ${Simbody_DIR}: built with NDEBUG; "
                 "the project defines NDEBUG too")
else()
  message(STATUS "Simbody ${Simbody_VERSION} in ${Simbody_DIR}: built without NDEBUG "
                 "(debug checks on); the project never defines NDEBUG")
endif()
