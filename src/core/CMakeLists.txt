add_library(bbplan_core
  termination.cpp
)
add_library(bbplan::core ALIAS bbplan_core)
target_include_directories(bbplan_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bbplan>)
target_compile_features(bbplan_core PUBLIC cxx_std_20)
target_link_libraries(bbplan_core PRIVATE bbplan_warnings)
set_target_properties(bbplan_core PROPERTIES EXPORT_NAME core)
