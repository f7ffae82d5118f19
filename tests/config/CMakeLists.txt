# The scenario library (fsw/config): every check rejects a bad value naming file, key and value;
# the shipped scenario files load with the numbers the papers print.
fsw_add_gtest(test_scenario_config SOURCES test_scenario_config.cpp LIBS fsw_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_scenario_config PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
# The fsw's mapping of the scenario tables onto the executive configuration (fsw/app/fsw_config).
fsw_add_gtest(test_fsw_config SOURCES test_fsw_config.cpp LIBS fsw_app_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_fsw_config PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
# The sim's command-line overrides take the same ranges as the file: a clear error, exit != 0
# and no abort (sim --duration-periods inf or 1e300 aborted with exit 134 in vector::reserve).
add_test(NAME sim.cli_rejects_out_of_range_overrides
         COMMAND sh -c "for a in 'inf' '1e300' 'nan' '-1'; do $<TARGET_FILE:sim> -s ${CMAKE_SOURCE_DIR}/sim/scenarios/cho2013_sil.toml --lcm-url memq:// --lcm-url-fsw memq:// --can lcm --wait-fsw 0 --max-steps 1 -q --duration-periods $a; rc=$?; [ $rc -ne 0 ] && [ $rc -lt 128 ] || exit 1; done; for o in '--noise 2' '--disturbance 7' '--step-timeout-ms 99999999'; do $<TARGET_FILE:sim> -s ${CMAKE_SOURCE_DIR}/sim/scenarios/cho2013_sil.toml --lcm-url memq:// --lcm-url-fsw memq:// --can lcm --wait-fsw 0 --max-steps 1 -q $o; rc=$?; [ $rc -ne 0 ] && [ $rc -lt 128 ] || exit 1; done")
set_tests_properties(sim.cli_rejects_out_of_range_overrides PROPERTIES LABELS unit TIMEOUT 60)
# An unknown table or key (misspelt, or in the wrong table) is refused naming the nearest
# accepted one; every shipped scenario file has only accepted names.
fsw_add_gtest(test_scenario_keys SOURCES test_scenario_keys.cpp LIBS fsw_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_scenario_keys PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
# sim and fsw refuse a misspelt key or table before opening any socket (strace), with the
# library's message; inside a network namespace of its own (the control run opens LCM sockets).
add_test(NAME config.cli_rejects_unknown_keys
         COMMAND ${CMAKE_SOURCE_DIR}/tests/ground/run_in_netns.sh ${FSW_DDS_CONFIG_FILE}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_rejects_unknown_keys.sh $<TARGET_FILE_DIR:sim>
                 ${CMAKE_SOURCE_DIR}/sim/scenarios ${CMAKE_CURRENT_BINARY_DIR}/cli_unknown_keys)
set_tests_properties(config.cli_rejects_unknown_keys PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
# [[faults]]: every bad entry refused naming file, entry, key, value and range; overlaps refused.
fsw_add_gtest(test_fault_table SOURCES test_fault_table.cpp LIBS fsw_config LABELS unit TIMEOUT 60)
target_compile_definitions(test_fault_table PRIVATE FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
# fsw, sim and ground-console refuse an out-of-range option or scenario number (tiny rates,
# NaN or negative times, a spacecraft id outside the fleet) naming it, and a SIGTERM ends fsw
# and a free-running sim at once at the slowest pace accepted (in a namespace of its own).
add_test(NAME config.cli_option_ranges
         COMMAND ${CMAKE_SOURCE_DIR}/tests/ground/run_in_netns.sh ${FSW_DDS_CONFIG_FILE}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_option_ranges.sh $<TARGET_FILE_DIR:sim>
                 ${CMAKE_SOURCE_DIR}/sim/scenarios ${CMAKE_CURRENT_BINARY_DIR}/cli_option_ranges)
set_tests_properties(config.cli_option_ranges PROPERTIES LABELS unit TIMEOUT 240 SKIP_RETURN_CODE 77)
