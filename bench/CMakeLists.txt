# Benchmarks: run them by hand (they print figures); ctest does not run them.
add_executable(bench_advect_mesh advect_mesh_bench.cpp)
target_link_libraries(bench_advect_mesh PRIVATE meniscus_fluid benchmark::benchmark benchmark::benchmark_main)

add_executable(rls_scenarios rls_scenarios.cpp)
target_link_libraries(rls_scenarios PRIVATE meniscus_fluid meniscus_render)

add_executable(bench_voxelize voxelize_bench.cpp)
target_link_libraries(bench_voxelize PRIVATE meniscus_tracker benchmark::benchmark benchmark::benchmark_main)

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE meniscus_pipeline embree)

add_executable(fluid_bench fluid_bench.cpp)
target_link_libraries(fluid_bench PRIVATE meniscus_fluid)

add_executable(mesh_scenarios mesh_scenarios.cpp)
target_link_libraries(mesh_scenarios PRIVATE meniscus_fluid meniscus_render)

add_executable(remesh_locality remesh_locality.cpp)
target_link_libraries(remesh_locality PRIVATE meniscus_tracker)

add_executable(stress stress.cpp)
target_link_libraries(stress PRIVATE meniscus_fluid)
# The stress lane's seeded subset (issue 18): every run's defects fail the suite; liquid lost to
# thin-sheet erasure is printed, not failed, until sheets convert to RLS (bench/stress.cpp).
add_test(NAME Stress.SeededSubsetHasNoDefects
         COMMAND stress --runs 8 --passes 60 --seed 7 --losses-reported-only)
# The same with a third of the spheres RLS regions and mesh <-> RLS conversion on, the exported
# frame checked.
add_test(NAME Stress.SeededSubsetWithRegionsHasNoDefects
         COMMAND stress --runs 8 --passes 60 --seed 7 --rls --interconversion --losses-reported-only)

# Seed 1000052 (run 49 of seed 1, three liquids in converging zones, a region among them): two
# liquids passed through each other in a lens between the 2h nodes at pass 29, which no cell
# test saw; the crossings' cells are now marked (tracker/crossing_materials).
add_test(NAME Stress.Seed1000052LensBetweenNodesIsRemeshed
         COMMAND stress --first 49 --runs 1 --passes 40 --rls --interconversion --losses-reported-only)

add_executable(export_offsets export_offsets.cpp)
target_link_libraries(export_offsets PRIVATE meniscus_pipeline)

add_executable(bench_quality quality_bench.cpp)
target_link_libraries(bench_quality PRIVATE meniscus_tracker benchmark::benchmark benchmark::benchmark_main)
