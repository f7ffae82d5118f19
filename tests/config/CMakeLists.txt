# The scenario library (fsw/config): every check rejects a bad value naming file, key and value;
# the shipped scenario files load with the numbers the papers print.
fsw_add_gtest(test_scenario_config SOURCES test_scenario_config.cpp LIBS fsw_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_scenario_config PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
