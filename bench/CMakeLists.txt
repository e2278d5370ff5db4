# Benchmarks: run them by hand (they print figures); ctest does not run them.
add_executable(bench_advect_mesh advect_mesh_bench.cpp)
target_link_libraries(bench_advect_mesh PRIVATE meniscus_fluid benchmark::benchmark benchmark::benchmark_main)
