add_library(bbplan_io
  config_node.cpp
  config.cpp
  output.cpp
)
add_library(bbplan::io ALIAS bbplan_io)
target_link_libraries(bbplan_io PUBLIC bbplan::instant bbplan::deform bbplan::global yaml-cpp nlohmann_json::nlohmann_json PRIVATE bbplan_warnings)
target_compile_definitions(bbplan_io PRIVATE BBPLAN_VERSION="${PROJECT_VERSION}")
