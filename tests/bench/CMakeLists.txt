# Benchmarks (Google Benchmark): programs, not tests.
add_executable(bench-formation-keeping bench_formation_keeping.cpp)
target_link_libraries(bench-formation-keeping PRIVATE fsw_gnc benchmark::benchmark test_warnings)
target_include_directories(bench-formation-keeping PRIVATE ${CMAKE_SOURCE_DIR}/tests)
