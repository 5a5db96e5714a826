add_library(bbplan_deform
  joint_path_spline.cpp
  spline_coordinates.cpp
  path_cost.cpp
  sparse_deformation.cpp
  reduced_deformation.cpp
  ipopt_deformation.cpp
  ipopt_clock.cpp
  mumps_save_estimate.cpp
  ldl_linear_solver.cpp
  block_kkt_factorisation.cpp
  bunch_kaufman.cpp
  nlopt_deformation.cpp
  path_deformer.cpp
  full_space_deformation.cpp
)
add_library(bbplan::deform ALIAS bbplan_deform)
target_link_libraries(bbplan_deform PUBLIC bbplan::selfmotion PRIVATE PkgConfig::IPOPT NLopt::nlopt ${BBPLAN_LDL_LIBRARIES} LAPACK::LAPACK bbplan_warnings)
# (LAPACK's arithmetic to the bit: no fused multiply-adds, whatever the target's -march)
set_source_files_properties(bunch_kaufman.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
if(BBPLAN_IPOPT_CLOCK)
  set_source_files_properties(ipopt_clock.cpp PROPERTIES COMPILE_DEFINITIONS BBPLAN_IPOPT_CLOCK)
endif()
if(BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE)
  set_source_files_properties(mumps_save_estimate.cpp PROPERTIES COMPILE_DEFINITIONS BBPLAN_SKIP_MUMPS_SAVE_ESTIMATE)
endif()
set_target_properties(bbplan_deform PROPERTIES EXPORT_NAME deform)
