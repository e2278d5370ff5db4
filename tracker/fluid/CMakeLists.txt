add_library(meniscus_fluid STATIC
  analytic_fields.cpp
  block_layout.cpp
  mac_velocity.cpp
  advect_velocity.cpp
  solid_fractions.cpp
  wall_slip.cpp
  surface_velocity.cpp
  extrapolate_faces.cpp
  volume_control.cpp
  fluid_materials.cpp
  mic_pcg.cpp
  pressure_projection.cpp
  fluid_solver.cpp
  fluid_state.cpp)
target_link_libraries(meniscus_fluid PUBLIC meniscus_tracker)
