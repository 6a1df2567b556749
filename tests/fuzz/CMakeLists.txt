# libFuzzer target of the model loader, a project of its own configured with clang
# (tests/fuzz/run_fuzz.sh does it; tests/fuzz/README.md):
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#
# It takes the loader from the project's own targets, so it cannot go stale: the whole project
# is added below as a subdirectory (tests, figures and the Python module off) and the target
# links the library `shearer`, with the sources, include paths, Simbody and NDEBUG setting the
# project gives it. The two libraries are compiled with coverage for libFuzzer and with ASan and
# UBSan; Simbody and the other system libraries are not instrumented.
cmake_minimum_required(VERSION 3.18)
project(ShearerFuzz VERSION 0.1.0 LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz target needs clang with libFuzzer (Debian 12: packages clang "
                      "and libclang-rt-14-dev); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

get_filename_component(_shearer_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(SHEARER_BUILD_TESTS OFF CACHE BOOL "the fuzz build has no test suite" FORCE)
set(SHEARER_BUILD_VIZ OFF CACHE BOOL "the fuzz build draws nothing" FORCE)
set(SHEARER_PYTHON OFF CACHE BOOL "the fuzz build has no Python module" FORCE)
add_subdirectory(${_shearer_root} shearer)

# NDEBUG exactly as cmake/SimbodyNdebug.cmake decided for the Simbody found: it reaches the
# target through shearer_forces' interface. A -DNDEBUG in the flags of this folder (which the
# project's own flag clean-up does not reach) against a Simbody without it is refused.
get_directory_property(_shearer_ndebug DIRECTORY ${_shearer_root} DEFINITION
                       SHEARER_SIMBODY_NDEBUG)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _fuzz_bt)
if(NOT _shearer_ndebug AND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_fuzz_bt}}" MATCHES "-DNDEBUG")
  message(FATAL_ERROR "the fuzz build's flags define NDEBUG, but the Simbody found was built "
                      "without it (cmake/SimbodyNdebug.cmake): use CMAKE_BUILD_TYPE=Optimized")
endif()
message(STATUS "fuzz_model_loader: NDEBUG ${_shearer_ndebug}, as the Simbody found")

set(_fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                     -fno-omit-frame-pointer)
foreach(lib shearer shearer_forces)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${_fuzz_sanitizers})
endforeach()
add_executable(fuzz_model_loader ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_model_loader.cpp)
target_link_libraries(fuzz_model_loader PRIVATE shearer)
target_compile_options(fuzz_model_loader PRIVATE -Wall -Wextra -fsanitize=fuzzer
                                                 ${_fuzz_sanitizers})
target_link_options(fuzz_model_loader PRIVATE -fsanitize=fuzzer ${_fuzz_sanitizers})
