# The example built as a user's CMake project would: find_package(drillscope).
cmake_minimum_required(VERSION 3.25)
project(drillscope_example LANGUAGES C)
find_package(drillscope 0.1 REQUIRED)
add_executable(example example.c)
target_link_libraries(example PRIVATE drillscope::drillscope)
