add_library(bbplan_instant
  weighted_pseudoinverse.cpp
  sns.cpp
  instantaneous_planner.cpp
  start_projection.cpp
  bidirectional_planner.cpp
  sample_interpolation.cpp
)
add_library(bbplan::instant ALIAS bbplan_instant)
target_link_libraries(bbplan_instant PUBLIC bbplan::rikc PRIVATE bbplan_warnings)
