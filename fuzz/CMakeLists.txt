# libFuzzer targets (-DBBPLAN_FUZZ=ON, clang only; scripts/fuzz configures, builds and runs them).
# Every library is compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); a target links -fsanitize=fuzzer, which brings libFuzzer's main.
function(bbplan_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE bbplan::io bbplan_warnings)
  target_compile_definitions(${name} PRIVATE BBPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# (a) the YAML config: io::load_config, then what every command does with a config it loaded
bbplan_fuzzer(fuzz_config config_fuzzer.cpp)
# (b) numbers and expressions in pi (io::evaluate_expression), and the --q / --from lists of the
# command line (app::parse_configuration, parse_timed_configuration: compiled in from app/)
bbplan_fuzzer(fuzz_number number_fuzzer.cpp ${PROJECT_SOURCE_DIR}/app/cli_common.cpp)
target_include_directories(fuzz_number PRIVATE ${PROJECT_SOURCE_DIR}/app)
# (c) the joint path of `bbplan deform --initial` (io::read_path_csv)
bbplan_fuzzer(fuzz_path_csv path_csv_fuzzer.cpp)
