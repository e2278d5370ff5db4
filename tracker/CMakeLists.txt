add_library(meniscus_tracker STATIC
  surface_mesh.cpp
  volume_ledger.cpp
  mesh_connectivity.cpp
  mesh_validate.cpp
  mesh_overlap.cpp
  primitive_meshes.cpp
  winding_number.cpp
  rls_value.cpp
  srg.cpp
  marching_cubes.cpp
  regional_level_set.cpp
  advect_rls.cpp
  rls_contour.cpp
  region_rearrange.cpp
  region_coupling.cpp
  mesh_to_rls.cpp
  rls_to_mesh.cpp
  point_triangle.cpp
  triangle_grid.cpp
  redistance_rls.cpp
  voxelize.cpp
  mesh_distance.cpp
  material_estimate.cpp
  cell_test.cpp
  clip_mesh.cpp
  stitch.cpp
  triangle_bins.cpp
  sheet_rupture.cpp
  remesh.cpp
  topology_pass.cpp
  cell_materials.cpp
  contact_twins.cpp
  quality_mesh.cpp
  edge_split.cpp
  edge_collapse.cpp
  edge_flip.cpp
  smooth_vertices.cpp
  pinch_vertices.cpp
  mesh_quality.cpp
  advect_mesh.cpp
  particles.cpp
  surface_tracker.cpp
  tracker_state.cpp)
target_include_directories(meniscus_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meniscus_tracker PUBLIC meniscus_base Eigen3::Eigen TBB::tbb)

add_subdirectory(fluid)
