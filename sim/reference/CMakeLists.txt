# Reference integrations of the formation-keeping paper (not flight code: may allocate).
add_library(sim_reference STATIC cho2013_scenario.cpp formation_reference.cpp)
target_include_directories(sim_reference PUBLIC ${CMAKE_SOURCE_DIR}/sim)
target_link_libraries(sim_reference PUBLIC fsw_gnc Boost::headers PRIVATE fsw_config project_warnings)
target_compile_definitions(sim_reference PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")

add_executable(formation-reference formation_reference_main.cpp)
target_link_libraries(formation-reference PRIVATE sim_reference CLI11::CLI11 project_warnings)
