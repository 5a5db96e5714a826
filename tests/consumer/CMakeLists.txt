# A project outside bbplan's tree that uses an installed bbplan as any other project would:
# find_package(bbplan) and link bbplan::global. Built and run by tests/consumer/run.sh (a CTest test).
cmake_minimum_required(VERSION 3.22)
project(bbplan_consumer LANGUAGES CXX)
find_package(bbplan 0.1 REQUIRED)
add_executable(solve_task1 solve_task1.cpp)
target_link_libraries(solve_task1 PRIVATE bbplan::global bbplan::arms)
