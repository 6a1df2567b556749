# The model loader's fuzz target (tests/fuzz/README.md): built with clang in a folder of its own
# from the project's targets, so it cannot rot, and run for 60 s on its corpus; a finding fails.
# Label fuzz: the instrumented build of the library takes a while (ctest -LE fuzz leaves it out).
find_program(SHEARER_CLANGXX NAMES clang++ clang++-14)
if(SHEARER_CLANGXX)
  add_test(NAME fuzz_model_loader_60s
    COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh 60 ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz_model_loader_60s PROPERTIES LABELS fuzz TIMEOUT 3600
    ENVIRONMENT "CXX=${SHEARER_CLANGXX}")
else()
  message(STATUS "fuzz_model_loader_60s not defined: no clang++ (Debian 12: clang, "
                 "libclang-rt-14-dev)")
endif()
