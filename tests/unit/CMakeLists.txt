# Unit tests of the GNC library: each module against an analytical or independent truth.
fsw_add_gtest(test_gnc_orbit SOURCES test_earth_gravity.cpp test_hill_frame.cpp
  LIBS fsw_gnc Boost::headers LABELS unit)
fsw_add_gtest(test_gnc_attitude SOURCES test_quaternion.cpp LIBS fsw_gnc Boost::headers LABELS unit)
fsw_add_gtest(test_gnc_formation_keeping SOURCES test_constraints.cpp test_control_law.cpp
  LIBS fsw_gnc LABELS unit)
fsw_add_gtest(test_gnc_hold_prediction SOURCES test_hold_prediction.cpp LIBS fsw_gnc LABELS unit)
# The allocation test links its own build of the GNC library with assertions on, so that
# Eigen's EIGEN_RUNTIME_NO_MALLOC guard (an eigen_assert, compiled out under NDEBUG) is live.
add_library(fsw_gnc_checked STATIC ${FSW_GNC_SOURCES})
target_include_directories(fsw_gnc_checked PUBLIC ${CMAKE_SOURCE_DIR}/fsw)
target_link_libraries(fsw_gnc_checked PUBLIC Eigen3::Eigen PRIVATE project_warnings)
target_compile_definitions(fsw_gnc_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(fsw_gnc_checked PUBLIC -UNDEBUG PRIVATE -fno-exceptions)
fsw_add_gtest(test_gnc_formation_keeping_allocations
  SOURCES test_formation_keeping_allocations.cpp LIBS fsw_gnc_checked LABELS unit)
fsw_count_allocations(test_gnc_formation_keeping_allocations)
# The one mode table against the DBC's value tables and the designed transition matrix.
fsw_add_gtest(test_modes SOURCES test_modes.cpp LIBS fsw_interfaces LABELS unit TIMEOUT 30)
target_compile_definitions(test_modes PRIVATE FSW_DBC_FILE="${FSW_DBC_FILE}")
