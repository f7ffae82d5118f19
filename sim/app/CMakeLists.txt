# The sim program (SIL plant process): set-up (sim_setup), the lockstep loop (lockstep_runner)
# and the reports (run_summary). sim_fleet: the followers' placement and the inter-follower
# safety record, the fault injector of [[faults]], the check of the fsw's statuses (also linked by
# tests/plant).
add_library(sim_fleet STATIC fleet_setup.cpp fleet_safety.cpp fault_injector.cpp status_check.cpp)
target_include_directories(sim_fleet PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(sim_fleet PUBLIC sim_plant sim_reference fsw_config nlohmann_json::nlohmann_json
                      PRIVATE project_warnings)
add_executable(sim sim_main.cpp sim_setup.cpp lockstep_runner.cpp run_summary.cpp)
target_include_directories(sim PRIVATE ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(sim PRIVATE sim_fleet sim_plant sim_reference fsw_io fsw_config CLI11::CLI11 nlohmann_json::nlohmann_json
                      project_warnings)
