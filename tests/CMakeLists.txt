include(GoogleTest)

# One test executable per module; each test is discovered and run by ctest on its own.
# PRE_TEST lists the tests when ctest runs rather than when the executable is built: for a
# test per data file, so that a new file is a new test without a rebuild.
function(meniscus_tests name)
  cmake_parse_arguments(ARG "PRE_TEST" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MENISCUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MENISCUS_EXE="$<TARGET_FILE:meniscus>")
  set(env "")
  if(MENISCUS_SANITIZE)
    set(env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()
  set(mode POST_BUILD)
  if(ARG_PRE_TEST)
    set(mode PRE_TEST)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE ${mode} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${env}")
endfunction()

meniscus_tests(tracker_tests
  SOURCES tracker/primitive_meshes_test.cpp tracker/mesh_validate_test.cpp tracker/mesh_connectivity_test.cpp tracker/triangle_bins_test.cpp
          tracker/advect_mesh_test.cpp tracker/winding_number_test.cpp
          tracker/rls_value_test.cpp tracker/srg_test.cpp tracker/marching_cubes_test.cpp
          tracker/rls_test.cpp tracker/redistance_test.cpp tracker/voxelize_test.cpp
          tracker/cell_test_test.cpp tracker/crossing_materials_test.cpp tracker/cell_materials_test.cpp tracker/mesh_quality_test.cpp
          tracker/remesh_test.cpp tracker/topology_property_test.cpp tracker/volume_ledger_test.cpp
          tracker/region_coupling_test.cpp tracker/attached_regions_test.cpp tracker/particles_test.cpp
          tracker/interconversion_test.cpp tracker/sheet_rupture_test.cpp tracker/tangled_sheets_test.cpp tracker/triangle_grid_test.cpp
          tracker/volume_restoration_test.cpp
  LIBS meniscus_fluid)
meniscus_tests(fluid_tests
  SOURCES fluid/analytic_fields_test.cpp fluid/fluid_solver_test.cpp fluid/volume_control_test.cpp
          fluid/surface_velocity_test.cpp fluid/wall_slip_test.cpp
  LIBS meniscus_fluid)
meniscus_tests(render_tests
  SOURCES render/preview_test.cpp render/image_test.cpp render/path_tracer_test.cpp
  LIBS meniscus_render)
meniscus_tests(pipeline_tests
  SOURCES pipeline/scene_parse_test.cpp pipeline/bad_scene_test.cpp pipeline/mesh_io_test.cpp pipeline/ply_reader_test.cpp
          pipeline/initial_surfaces_test.cpp pipeline/output_files_test.cpp pipeline/cli_test.cpp
          pipeline/simulation_test.cpp pipeline/output_safety_test.cpp pipeline/export_test.cpp
          pipeline/checkpoint_test.cpp
  LIBS meniscus_pipeline assimp::assimp OpenVDB::openvdb)
add_dependencies(pipeline_tests meniscus)
# The regression corpus (tests/regressions/README.md): one test per case.
meniscus_tests(regression_tests PRE_TEST
  SOURCES regressions/replay_test.cpp
  LIBS meniscus_pipeline)
add_dependencies(regression_tests meniscus)
# The exports in a real client: Debian's Blender imports a run (tests/blender/).
add_test(NAME Blender.ImportBuildsClosedAnimatedLiquids
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/blender/blender_import_test.py $<TARGET_FILE:meniscus> ${PROJECT_SOURCE_DIR})
set_tests_properties(Blender.ImportBuildsClosedAnimatedLiquids PROPERTIES TIMEOUT 600)
if(MENISCUS_SANITIZE)
  set_tests_properties(Blender.ImportBuildsClosedAnimatedLiquids PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
# The render farm on a real single-node Slurm that the test starts (tests/slurm/).
add_test(NAME Slurm.FarmRendersChunksAndMakesTheVideo
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_farm_test.py $<TARGET_FILE:meniscus> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.FarmRendersChunksAndMakesTheVideo PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
if(MENISCUS_SANITIZE)
  set_tests_properties(Slurm.FarmRendersChunksAndMakesTheVideo PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
