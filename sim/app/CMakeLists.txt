# The sim program (SIL plant process): set-up (sim_setup), the lockstep loop (lockstep_runner)
# and the reports (run_summary).
add_executable(sim sim_main.cpp sim_setup.cpp fleet_setup.cpp fleet_safety.cpp lockstep_runner.cpp run_summary.cpp)
target_include_directories(sim PRIVATE ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(sim PRIVATE sim_plant sim_reference fsw_io fsw_config CLI11::CLI11 nlohmann_json::nlohmann_json
                      project_warnings)
