# The sim program (SIL plant process).
add_executable(sim sim_main.cpp)
target_link_libraries(sim PRIVATE sim_plant sim_reference fsw_io CLI11::CLI11 nlohmann_json::nlohmann_json
                      fsw_config project_warnings)
