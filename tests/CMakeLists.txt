find_package(GTest REQUIRED)
include(GoogleTest)

function(bbplan_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE bbplan::io bbplan::arms GTest::gtest_main bbplan_warnings)
  target_compile_definitions(${name} PRIVATE BBPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

bbplan_test(test_core core/test_termination.cpp)
bbplan_test(test_rikc rikc/test_forward_map.cpp rikc/test_actuator_map.cpp rikc/test_task_paths.cpp
            rikc/test_jacobian_singular_values.cpp)
bbplan_test(test_instant instant/test_weighted_pseudoinverse.cpp instant/test_sns.cpp
            instant/test_instantaneous_planner.cpp instant/test_dormand_prince.cpp)
bbplan_test(test_allocation instant/test_allocation.cpp)
target_link_libraries(test_allocation PRIVATE bbplan::deform)
bbplan_test(test_io io/test_config.cpp io/test_docs.cpp io/test_fuzz_regressions.cpp)

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.sh $<TARGET_FILE:bbplan> ${PROJECT_SOURCE_DIR})
# about 90 s in Release (a Ch. 4 crank solve among its runs: 10 s, 450 s of CPU under ASan since its
# pieces are also seeded by their DP and its window bounds are on, session 16), many times that under
# the sanitizers
set_tests_properties(cli PROPERTIES TIMEOUT 2400)
add_test(NAME bad_input_catalogue COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_input_catalogue.sh $<TARGET_FILE:bbplan> ${PROJECT_SOURCE_DIR})
add_test(NAME reliability COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/reliability_test.sh $<TARGET_FILE:bbplan> ${PROJECT_SOURCE_DIR})
add_test(NAME sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/sweep_test.sh $<TARGET_FILE:bbplan> ${PROJECT_SOURCE_DIR})
# about 45 s in Release, 190-485 s under the sanitizers (several solves): above ctest --timeout 600
set_tests_properties(sweep PROPERTIES TIMEOUT 1500)
bbplan_test(test_selfmotion selfmotion/test_self_motion_tracer.cpp selfmotion/test_bidirectional_task3.cpp
            selfmotion/test_self_motion_recentring.cpp selfmotion/test_self_motion_atlas.cpp
)
target_link_libraries(test_selfmotion PRIVATE bbplan::selfmotion)
bbplan_test(test_feasible feasible/test_boundary_edge.cpp feasible/test_feasible_slice.cpp)
target_link_libraries(test_feasible PRIVATE bbplan::feasible)
bbplan_test(test_deform deform/test_path_cost.cpp deform/test_reduced_deformation.cpp deform/test_path_deformer.cpp
            deform/test_homotopy_guard.cpp deform/test_sparse_deformation.cpp deform/test_ldl_linear_solver.cpp
            deform/test_ipopt_clock.cpp deform/test_mumps_save_estimate.cpp deform/test_block_kkt_factorisation.cpp
            deform/test_bunch_kaufman.cpp)
target_link_libraries(test_deform PRIVATE bbplan::deform LAPACK::LAPACK)
bbplan_test(test_arms arms/test_rikc_manifolds.cpp)
target_link_libraries(test_arms PRIVATE bbplan::selfmotion)
bbplan_test(test_roadmap roadmap/test_roadmap.cpp)
target_link_libraries(test_roadmap PRIVATE bbplan::roadmap)
bbplan_test(test_global global/test_solver.cpp global/test_termination.cpp global/test_rikc_route_solver.cpp global/test_rikc_multistart.cpp global/test_rikc_dynamic_programming.cpp)
target_link_libraries(test_global PRIVATE bbplan::global bbplan::sweep)
# wall-clock budgets: alone on the machine
add_executable(test_budgets global/test_budgets.cpp)
target_link_libraries(test_budgets PRIVATE bbplan::io bbplan::global GTest::gtest_main bbplan_warnings)
target_compile_definitions(test_budgets PRIVATE BBPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_budgets DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)

# find_package(bbplan) from an installed tree, by a project outside it (tests/consumer).
add_test(NAME consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# Expected numerical outcomes are statuses, not exceptions (STYLE.md 5): outside io and the sweep
# file's parser and planner (whose catch sites only rethrow a YAML error as bb::InvalidInput with the
# key), no catch in src but at an exception boundary (a C library's callback, where an exception
# must become a status).
add_test(NAME no_catch_in_algorithms
         COMMAND sh -c "! grep -rn 'catch *(' src --include=*.cpp --include=*.hpp | grep -v '^src/io/' | grep -v '^src/sweep/sweep_spec.cpp' | grep -v '^src/sweep/sweep_plan.cpp' | grep -v 'exception boundary'"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
