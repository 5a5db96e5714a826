add_library(bbplan_sweep
  sweep_spec.cpp
  sweep_plan.cpp
  results_table.cpp
  task_family.cpp
)
add_library(bbplan::sweep ALIAS bbplan_sweep)
target_link_libraries(bbplan_sweep PUBLIC bbplan::core bbplan::io yaml-cpp nlohmann_json::nlohmann_json PRIVATE bbplan_warnings)
set_target_properties(bbplan_sweep PROPERTIES EXPORT_NAME sweep)
