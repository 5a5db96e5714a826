add_library(bbplan_arms
  planar_3r/four_bar_self_motion.cpp
  planar_3r/planar_three_r_bifurcations.cpp
  planar_3r_vsa/rikc_self_motion_manifolds.cpp
  planar_3r_vsa/rikc_coregular_values.cpp
  planar_3r_vsa/rikc_alignment_crossings.cpp
  planar_3r_vsa/sampled_solution_surface.cpp
  planar_3r_vsa/surface_classes.cpp
  planar_3r_vsa/rikc_joint_limit_bifurcations.cpp
  planar_3r_vsa/rikc_roadmap.cpp
  planar_3r_vsa/rikc_routes.cpp
  arm_factory.cpp
)
add_library(bbplan::arms ALIAS bbplan_arms)
target_link_libraries(bbplan_arms PUBLIC bbplan::roadmap bbplan::feasible PRIVATE bbplan_warnings)
set_target_properties(bbplan_arms PROPERTIES EXPORT_NAME arms)
