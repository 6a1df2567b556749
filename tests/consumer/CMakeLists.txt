# A tiny Simbody program outside this project that finds the installed force-element
# package and uses one element: the plugin contract.
cmake_minimum_required(VERSION 3.18)
project(ShearerForcesConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ShearerForces REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE shearer::forces)
