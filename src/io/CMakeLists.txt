add_library(bbplan_io
  config_node.cpp
  config.cpp
  option_registry.cpp
  global_summaries.cpp
  output.cpp
)
add_library(bbplan::io ALIAS bbplan_io)
target_link_libraries(bbplan_io PUBLIC bbplan::instant bbplan::deform bbplan::global yaml-cpp nlohmann_json::nlohmann_json PRIVATE bbplan_warnings)
# the revision at configure time (scripts/build configures before every build)
execute_process(COMMAND git describe --always --dirty --abbrev=12 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE BBPLAN_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR BBPLAN_GIT_REVISION STREQUAL "")
  set(BBPLAN_GIT_REVISION "unknown")
endif()
target_compile_definitions(bbplan_io PRIVATE BBPLAN_VERSION="${PROJECT_VERSION}" BBPLAN_GIT_REVISION="${BBPLAN_GIT_REVISION}")
