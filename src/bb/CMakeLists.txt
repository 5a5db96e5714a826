add_library(bbplan_bb
  joint_path.cpp
  global_problem.cpp
  subtask_classes.cpp
  route_search.cpp
  route_joiner.cpp
  window_bounds.cpp
  bb_solver.cpp
  multistart.cpp
  dynamic_programming.cpp
)
add_library(bbplan::bb ALIAS bbplan_bb)
target_link_libraries(bbplan_bb PUBLIC bbplan::roadmap bbplan::deform PRIVATE bbplan_warnings)
set_target_properties(bbplan_bb PROPERTIES EXPORT_NAME bb)
