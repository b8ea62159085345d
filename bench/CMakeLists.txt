# Micro-benchmarks (Google Benchmark): neighbour search, operators and a whole step on
# a square block of fluid at rest in a tank, at several particle counts.
add_executable(isph_bench bench_core.cpp)
target_link_libraries(isph_bench PRIVATE isph::isph benchmark::benchmark isph_warnings)
