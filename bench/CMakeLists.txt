# shearer_bench: the performance benchmark (bench/README.md). Not part of ctest.
find_package(Threads REQUIRED)
add_executable(shearer_bench shearer_bench.cpp)
target_link_libraries(shearer_bench PRIVATE shearer shearer_startup_check CLI11::CLI11 Threads::Threads)
target_compile_options(shearer_bench PRIVATE ${SHEARER_WARNINGS})
# video_bench: the cost of --video on a scenario run, in whole-process pairs (bench/README.md,
# "Video"). It runs the scenario executable as a child, so it only needs the child helpers.
add_executable(video_bench video_bench.cpp)
target_link_libraries(video_bench PRIVATE shearer shearer_startup_check CLI11::CLI11)
target_compile_options(video_bench PRIVATE ${SHEARER_WARNINGS})
