# Reference run of the two-thruster reconfiguration (Yoshimura 2018, Section 4).
add_library(reconfig_sim STATIC simulation.cpp navigation.cpp)
target_include_directories(reconfig_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(reconfig_sim PUBLIC fsw_gnc_reconfiguration PRIVATE project_warnings)

add_executable(reconfig-reference main.cpp)
target_link_libraries(reconfig-reference PRIVATE reconfig_sim CLI11::CLI11 nlohmann_json::nlohmann_json
  project_warnings)
