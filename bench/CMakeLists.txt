# Micro-benchmarks (Google Benchmark, where it is installed): neighbour search, operators
# and a whole step on a square block of fluid at rest in a tank, at several particle counts.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(isph_bench bench_core.cpp)
  target_link_libraries(isph_bench PRIVATE isph::isph benchmark::benchmark isph_warnings)
endif()

# The 3D dam break timed step by step (a plain program with CLI11 options):
# build/bench/dam-break-3d-bench --threads 2 (docs/performance.md).
add_executable(isph_dam_break_3d dam_break_3d.cpp)
set_target_properties(isph_dam_break_3d PROPERTIES OUTPUT_NAME dam-break-3d-bench)
target_link_libraries(isph_dam_break_3d PRIVATE isph::isph CLI11::CLI11 isph_warnings)
if(ISPH_BUILD_TESTS)
  # Its command line: the column's exact fluid count, the report's lines, the exit codes.
  add_test(NAME cli.dam_break_3d COMMAND ${CMAKE_COMMAND}
    -DBENCH=$<TARGET_FILE:isph_dam_break_3d> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/dam_break_3d_work
    -P ${PROJECT_SOURCE_DIR}/tests/cli_dam_break_3d.cmake)
  set_tests_properties(cli.dam_break_3d PROPERTIES ENVIRONMENT ${ISPH_TEST_ENVIRONMENT} LABELS cli TIMEOUT 120)
endif()
