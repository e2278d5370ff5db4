# libFuzzer targets (issue 18): the scene parser and mesh-file bodies, under ASan + UBSan.
# MENISCUS_FUZZ=ON builds these alone, from the few sources the two inputs reach, so that the
# CI lane compiles a dozen files instead of the tracker, the solver and the renderers.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MENISCUS_FUZZ needs clang with libFuzzer: configure with CC=clang CXX=clang++")
endif()
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-fsanitize=fuzzer-no-link ${sanitizers} -fno-omit-frame-pointer)
add_link_options(${sanitizers})

set(src ${PROJECT_SOURCE_DIR})
add_library(meniscus_fuzz_inputs STATIC
  ${src}/base/check.cpp
  ${src}/render/image.cpp
  ${src}/tracker/surface_mesh.cpp
  ${src}/tracker/mesh_connectivity.cpp
  ${src}/tracker/mesh_validate.cpp
  ${src}/pipeline/json_reader.cpp
  ${src}/pipeline/memory_estimate.cpp
  ${src}/pipeline/scene_parse.cpp
  ${src}/pipeline/simulation_keys.cpp
  ${src}/pipeline/mesh_io.cpp
  ${src}/pipeline/ply_reader.cpp
  ${src}/pipeline/ply_writer.cpp
  ${src}/pipeline/mesh_body.cpp)
target_include_directories(meniscus_fuzz_inputs PUBLIC ${src})
target_link_libraries(meniscus_fuzz_inputs PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp PkgConfig::STB)

foreach(target scene_parse mesh_body)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE meniscus_fuzz_inputs)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
