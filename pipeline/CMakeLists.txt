add_library(meniscus_pipeline STATIC
  json_reader.cpp
  memory_estimate.cpp
  scene_parse.cpp
  mesh_io.cpp
  ply_reader.cpp
  ply_writer.cpp
  export_mesh.cpp
  export_interfaces.cpp
  gltf_writer.cpp
  vdb_writer.cpp
  mesh_body.cpp
  body_shapes.cpp
  initial_surfaces.cpp
  output_files.cpp
  frame_stats.cpp
  progress.cpp
  frame_advance.cpp
  velocity_source.cpp
  render_bridge.cpp
  simulation.cpp
  frame_sink.cpp
  preview_sink.cpp
  render_sink.cpp
  turntable_sink.cpp
  mesh_export_sink.cpp
  stats_sink.cpp
  run_scene.cpp
  contact_sheet.cpp
  render_cached.cpp
  video.cpp
  render_farm.cpp
  stop_request.cpp
  simulation_keys.cpp
  checkpoint.cpp)
target_include_directories(meniscus_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meniscus_pipeline
  PUBLIC meniscus_fluid meniscus_render meniscus_tracker nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp OpenVDB::openvdb PkgConfig::STB)

add_executable(meniscus main.cpp)
target_link_libraries(meniscus PRIVATE meniscus_pipeline CLI11::CLI11)
