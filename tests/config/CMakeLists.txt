# The scenario library (fsw/config): every check rejects a bad value naming file, key and value;
# the shipped scenario files load with the numbers the papers print.
fsw_add_gtest(test_scenario_config SOURCES test_scenario_config.cpp LIBS fsw_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_scenario_config PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
# The fsw's mapping of the scenario tables onto the executive configuration (fsw/app/fsw_config).
fsw_add_gtest(test_fsw_config SOURCES test_fsw_config.cpp LIBS fsw_app_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_fsw_config PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
