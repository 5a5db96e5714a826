add_library(bbplan_rikc
  vsa_profile.cpp
  planar_chain.cpp
  task_space.cpp
  forward_map.cpp
  jacobian_singular_values.cpp
  actuator_map.cpp
  cubic_spline.cpp
  scalar_profile.cpp
  motion_path.cpp
  compliance_path.cpp
  task_manipulation_path.cpp
  thesis_models.cpp
  end_conditions.cpp
  problem.cpp
)
add_library(bbplan::rikc ALIAS bbplan_rikc)
# exact zeros for proportional rows (rikc::relative_smallest_singular_value): no fused multiply-adds
set_source_files_properties(jacobian_singular_values.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(bbplan_rikc PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bbplan>)
target_link_libraries(bbplan_rikc PUBLIC bbplan::core Eigen3::Eigen PRIVATE bbplan_warnings)
target_compile_features(bbplan_rikc PUBLIC cxx_std_20)
