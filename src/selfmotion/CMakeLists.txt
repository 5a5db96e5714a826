add_library(bbplan_selfmotion
  self_motion_path.cpp
  self_motion_atlas.cpp
  self_motion_tracer.cpp
  manifold_search.cpp
  singular_branches.cpp
)
add_library(bbplan::selfmotion ALIAS bbplan_selfmotion)
target_link_libraries(bbplan_selfmotion PUBLIC bbplan::instant PRIVATE bbplan_warnings)
set_target_properties(bbplan_selfmotion PROPERTIES EXPORT_NAME selfmotion)
