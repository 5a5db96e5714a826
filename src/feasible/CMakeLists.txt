add_library(bbplan_feasible
  boundary_edge_planner.cpp
  feasible_slice.cpp
)
add_library(bbplan::feasible ALIAS bbplan_feasible)
target_link_libraries(bbplan_feasible PUBLIC bbplan::selfmotion PRIVATE bbplan_warnings)
set_target_properties(bbplan_feasible PROPERTIES EXPORT_NAME feasible)
