# shearer_bench: the performance benchmark (bench/README.md). Not part of ctest.
find_package(Threads REQUIRED)
add_executable(shearer_bench shearer_bench.cpp)
target_link_libraries(shearer_bench PRIVATE shearer shearer_startup_check CLI11::CLI11 Threads::Threads)
target_compile_options(shearer_bench PRIVATE ${SHEARER_WARNINGS})
