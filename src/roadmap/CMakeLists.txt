add_library(bbplan_roadmap
  subtask_roadmap.cpp
  bifurcation_branch_roadmap.cpp
  connection_crossings.cpp
  roadmap_builder.cpp
)
add_library(bbplan::roadmap ALIAS bbplan_roadmap)
target_link_libraries(bbplan_roadmap PUBLIC bbplan::selfmotion Boost::headers PRIVATE bbplan_warnings)
set_target_properties(bbplan_roadmap PROPERTIES EXPORT_NAME roadmap)
