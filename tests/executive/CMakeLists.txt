# Executive tests: allocation, modes, rate groups, the GNC cycle's fault responses, and the
# zero-allocation proof of the control path.
fsw_add_gtest(test_executive SOURCES test_executive.cpp LIBS fsw_executive fsw_app_config sim_plant sim_reference LABELS executive TIMEOUT 120)
fsw_add_gtest(test_no_alloc SOURCES test_no_alloc.cpp LIBS fsw_executive fsw_app_config fsw_dds_executive_link sim_plant sim_reference LABELS executive TIMEOUT 120)
fsw_count_allocations(test_no_alloc)
fsw_add_gtest(test_executive_loop SOURCES test_executive_loop.cpp LIBS fsw_executive fsw_app_config sim_plant sim_reference LABELS executive TIMEOUT 120)
# Benchmark (not a test): build/<dir>/bin/bench_sil_executive
add_executable(bench_sil_executive bench_executive.cpp)
target_link_libraries(bench_sil_executive PRIVATE fsw_executive fsw_app_config sim_plant sim_reference benchmark::benchmark project_warnings)
target_include_directories(bench_sil_executive PRIVATE ${CMAKE_SOURCE_DIR}/sim)
# PD add-on of Eq. (89): closed loop against the plant with the Eq. (90) disturbance.
fsw_add_gtest(test_pd_addon SOURCES test_pd_addon.cpp LIBS fsw_executive fsw_app_config sim_plant sim_reference LABELS executive TIMEOUT 600)
target_compile_definitions(test_pd_addon PRIVATE PD_TEST_PERIODS=2.0)
fsw_add_gtest(test_parameter_profile SOURCES test_parameter_profile.cpp LIBS fsw_executive LABELS executive TIMEOUT 60)
fsw_add_gtest(test_reconfig_replan SOURCES test_reconfig_replan.cpp LIBS fsw_executive fsw_app_config sim_plant sim_reference LABELS executive TIMEOUT 60)
fsw_count_allocations(test_reconfig_replan)
