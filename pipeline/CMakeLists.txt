add_library(meniscus_pipeline STATIC
  json_reader.cpp
  memory_estimate.cpp
  scene_parse.cpp
  mesh_io.cpp
  body_shapes.cpp
  initial_surfaces.cpp
  output_files.cpp
  frame_stats.cpp
  progress.cpp
  velocity_source.cpp
  render_bridge.cpp
  run_scene.cpp)
target_include_directories(meniscus_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meniscus_pipeline
  PUBLIC meniscus_fluid meniscus_render meniscus_tracker nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp)

add_executable(meniscus main.cpp)
target_link_libraries(meniscus PRIVATE meniscus_pipeline CLI11::CLI11)
