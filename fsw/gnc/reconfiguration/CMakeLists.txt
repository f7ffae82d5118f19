# Two-thruster energy-optimal formation reconfiguration (Yoshimura 2018): pure math, fixed-size
# Eigen, no heap, no exceptions.
add_library(fsw_gnc_reconfiguration STATIC
  hcw.cpp
  relative_orbit.cpp
  modal.cpp
  min_energy.cpp
  elliptic_bc.cpp
  reference_angle.cpp
  attitude_bound.cpp
  tracker.cpp
  allocation.cpp
  controller_step.cpp
  replan.cpp
)
target_include_directories(fsw_gnc_reconfiguration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(fsw_gnc_reconfiguration PUBLIC fsw_gnc Eigen3::Eigen PRIVATE project_warnings)
target_compile_definitions(fsw_gnc_reconfiguration PUBLIC EIGEN_RUNTIME_NO_MALLOC EIGEN_NO_DEBUG)
target_compile_options(fsw_gnc_reconfiguration PRIVATE -fno-exceptions)
