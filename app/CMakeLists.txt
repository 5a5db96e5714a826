add_executable(bbplan
  bbplan.cpp
  cli_common.cpp
  run_control.cpp
  self_motion_output.cpp
  command_instantaneous.cpp
  command_eval.cpp
  command_selfmotion.cpp
  command_connect.cpp
  command_surface.cpp
  command_manifolds.cpp
  command_boundary.cpp
  command_deform.cpp
  command_global.cpp
  command_rikc_solve.cpp
  command_sweep.cpp
  sweep_mpi.cpp
)
target_link_libraries(bbplan PRIVATE bbplan::io bbplan::sweep bbplan::arms bbplan::feasible bbplan::selfmotion CLI11::CLI11 bbplan_warnings)
# MPI for distributed sweeps (mpirun -np N bbplan sweep ...): optional, the sweep runs locally without it
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(bbplan PRIVATE MPI::MPI_CXX)
  target_compile_definitions(bbplan PRIVATE BBPLAN_HAVE_MPI=1)
endif()
