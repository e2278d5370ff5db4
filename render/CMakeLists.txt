add_library(meniscus_render STATIC
  image.cpp
  camera.cpp
  preview.cpp
  path_tracer.cpp)
target_include_directories(meniscus_render PUBLIC ${PROJECT_SOURCE_DIR})
# Only OSMesa: it exports every gl entry point itself, and libGL next to it breaks glGetString.
target_link_libraries(meniscus_render PUBLIC meniscus_base Eigen3::Eigen PRIVATE PkgConfig::OSMESA PkgConfig::STB embree TBB::tbb)
