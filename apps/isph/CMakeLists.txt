# The command-line tool: one file per subcommand; main.cpp registers them and turns
# the library's errors into exit codes. Built as build/isph, where the README runs it.
add_executable(isph_cli
  cmd_bench.cpp
  cmd_cases.cpp
  cmd_reproduce.cpp
  cmd_run.cpp
  cmd_show.cpp
  cmd_validate.cpp
  main.cpp)
set_target_properties(isph_cli PROPERTIES
  OUTPUT_NAME isph
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(isph_cli PRIVATE isph::studies isph::run isph::io CLI11::CLI11 isph_warnings)
