add_executable(bbplan bbplan.cpp)
target_link_libraries(bbplan PRIVATE bbplan::io CLI11::CLI11 bbplan_warnings)
