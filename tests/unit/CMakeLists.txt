# Unit tests of the GNC library: each module against an analytical or independent truth.
fsw_add_gtest(test_gnc_orbit SOURCES test_earth_gravity.cpp test_hill_frame.cpp
  LIBS fsw_gnc Boost::headers LABELS unit)
fsw_add_gtest(test_gnc_attitude SOURCES test_quaternion.cpp LIBS fsw_gnc Boost::headers LABELS unit)
fsw_add_gtest(test_gnc_formation_keeping SOURCES test_constraints.cpp test_control_law.cpp
  LIBS fsw_gnc LABELS unit)
fsw_add_gtest(test_gnc_formation_keeping_allocations
  SOURCES test_formation_keeping_allocations.cpp ${CMAKE_SOURCE_DIR}/tests/support/allocation_counter.cpp
  LIBS fsw_gnc LABELS unit)
