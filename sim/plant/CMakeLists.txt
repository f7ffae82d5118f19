# SIL plant: truth dynamics (leader + follower), thruster model, truth errors; the two-thruster
# reconfiguration vehicle (Yoshimura 2018) in reconfig_plant.*; both behind the SilPlant interface
# of the lockstep runner (sil_plant.hpp, formation_keeping_sil_plant.*, reconfig_sil_plant.*).
add_library(sim_plant STATIC plant.cpp reconfig_plant.cpp formation_keeping_sil_plant.cpp reconfig_sil_plant.cpp)
target_include_directories(sim_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sim_plant PUBLIC fsw_gnc fsw_gnc_reconfiguration fsw_interfaces fsw_lcm_types
                      nlohmann_json::nlohmann_json PRIVATE project_warnings)
