# The base layer below every module: vectors and boxes, invariant checks, stopwatch,
# union-find, edge keys and integer hashing.
add_library(meniscus_base STATIC check.cpp)
target_include_directories(meniscus_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meniscus_base PUBLIC Eigen3::Eigen)
