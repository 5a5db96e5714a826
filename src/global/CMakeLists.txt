add_library(bbplan_global
  joint_path.cpp
  global_problem.cpp
  subtask_classes.cpp
  route_search.cpp
  route_joiner.cpp
  window_bounds.cpp
  boundary_task.cpp
  solver.cpp
  multistart.cpp
  rikc_multistart.cpp
  dynamic_programming.cpp
  rikc_dynamic_programming.cpp
  rikc_task_ends.cpp
  rikc_route_dp.cpp
  rikc_route_solver.cpp
)
add_library(bbplan::global ALIAS bbplan_global)
target_link_libraries(bbplan_global PUBLIC bbplan::arms bbplan::roadmap bbplan::deform PRIVATE bbplan_warnings)
set_target_properties(bbplan_global PROPERTIES EXPORT_NAME global)
