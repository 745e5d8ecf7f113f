# Benchmarks (Google Benchmark), built by default.
find_package(benchmark REQUIRED)

add_executable(estimator_bench estimator_bench.cpp)
target_link_libraries(estimator_bench PRIVATE imud_estimator benchmark::benchmark)
target_compile_definitions(estimator_bench PRIVATE IMUD_BENCH_DATA_DIR="${IMUD_DATA_DIR}")

# ipc_bench starts the real imud (see docs/performance.md for the figures).
add_executable(ipc_bench ipc_bench.cpp fanout_floor.cpp)
target_link_libraries(ipc_bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(ipc_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ipc_bench PRIVATE IMUD_BENCH_IMUD="$<TARGET_FILE:imud>")
add_dependencies(ipc_bench imud)
