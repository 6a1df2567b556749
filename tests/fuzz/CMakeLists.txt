# libFuzzer target of the model loader (opt-in: SHEARER_BUILD_FUZZ, clang only).
#
# Either a subdirectory of the main build, configured with clang:
#   CXX=clang++ cmake -S . -B build-fuzz -DSHEARER_BUILD_FUZZ=ON
# or a project of its own, which needs only urdfdom and tinyxml2 (tests/fuzz/run_fuzz.sh):
#   CXX=clang++ cmake -S tests/fuzz -B build-fuzz
# The target compiles the loader sources itself with -fsanitize=fuzzer,address,undefined, so
# nothing else in the build is instrumented.
cmake_minimum_required(VERSION 3.18)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(ShearerFuzz VERSION 0.1.0 LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(urdfdom REQUIRED)
  find_package(tinyxml2 REQUIRED)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz target needs clang with libFuzzer (Debian: clang-14, "
                      "libclang-rt-14-dev); configure with CXX=clang++")
endif()

get_filename_component(_shearer_root ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(_sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_executable(fuzz_model_loader
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_model_loader.cpp
  ${_shearer_root}/src/model/model_io.cpp
  ${_shearer_root}/src/model/units.cpp
  ${_shearer_root}/src/model/schema.cpp
  ${_shearer_root}/src/model/model_checks.cpp
  ${_shearer_root}/src/model/gear_geometry.cpp)
target_include_directories(fuzz_model_loader PRIVATE ${_shearer_root}/src)
target_compile_definitions(fuzz_model_loader PRIVATE SHEARER_VERSION="fuzz")
target_compile_options(fuzz_model_loader PRIVATE -O1 -g -Wall -Wextra ${_sanitizers})
target_link_options(fuzz_model_loader PRIVATE ${_sanitizers})
target_link_libraries(fuzz_model_loader PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)
