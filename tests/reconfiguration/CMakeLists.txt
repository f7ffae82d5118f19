# Tests of the two-thruster reconfiguration module (Yoshimura 2018) and its benchmark.
set(_rc_libs fsw_gnc_reconfiguration reconfig_sim)
fsw_add_gtest(test_reconfig_hcw_modal SOURCES test_hcw_modal.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_min_energy SOURCES test_min_energy.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_elliptic_bc SOURCES test_elliptic_bc.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_attitude_bound SOURCES test_attitude_bound.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_tracker_allocation SOURCES test_tracker_allocation.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_reference_run SOURCES test_reference_run.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_replanning SOURCES test_replanning.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_add_gtest(test_reconfig_no_alloc SOURCES test_no_alloc.cpp LIBS ${_rc_libs} LABELS reconfiguration)
fsw_count_allocations(test_reconfig_no_alloc)
fsw_add_gtest(test_reconfig_scenario_cases SOURCES test_scenario_cases.cpp LIBS ${_rc_libs} LABELS reconfiguration TIMEOUT 60)

# Benchmark (not a ctest test): bench-reconfig in <build>/bin.
add_executable(bench-reconfig bench_reconfig.cpp)
target_link_libraries(bench-reconfig PRIVATE fsw_gnc_reconfiguration benchmark::benchmark project_warnings)
target_include_directories(bench-reconfig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../sim ${CMAKE_CURRENT_SOURCE_DIR}/..)
