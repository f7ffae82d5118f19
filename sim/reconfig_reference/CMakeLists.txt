# Reference run of the two-thruster reconfiguration (Yoshimura 2018, Section 4); the cases are
# read from the scenario files (scenarios.*, through fsw/config).
add_library(reconfig_sim STATIC simulation.cpp navigation.cpp scenarios.cpp)
target_include_directories(reconfig_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(reconfig_sim PUBLIC fsw_gnc_reconfiguration PRIVATE fsw_config project_warnings)
target_compile_definitions(reconfig_sim PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")

add_executable(reconfig-reference main.cpp)
target_link_libraries(reconfig-reference PRIVATE reconfig_sim fsw_config CLI11::CLI11 nlohmann_json::nlohmann_json
  project_warnings)
