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
  command_boundary.cpp
  command_deform.cpp
  command_global.cpp
)
target_link_libraries(bbplan PRIVATE bbplan::io bbplan::arms bbplan::feasible bbplan::selfmotion CLI11::CLI11 bbplan_warnings)
