find_package(benchmark REQUIRED)
add_executable(bench_instantaneous bench_instantaneous.cpp)
target_include_directories(bench_instantaneous PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_instantaneous PRIVATE bbplan::instant benchmark::benchmark bbplan_warnings)

add_executable(bench_selfmotion bench_selfmotion.cpp)
target_link_libraries(bench_selfmotion PRIVATE bbplan::selfmotion bbplan::io benchmark::benchmark bbplan_warnings)
target_compile_definitions(bench_selfmotion PRIVATE BBPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_deform bench_deform.cpp)
target_link_libraries(bench_deform PRIVATE bbplan::deform bbplan::arms benchmark::benchmark bbplan_warnings)

add_executable(bench_bb bench_bb.cpp)
target_link_libraries(bench_bb PRIVATE bbplan::global bbplan::arms bbplan::io benchmark::benchmark bbplan_warnings)
target_compile_definitions(bench_bb PRIVATE BBPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
