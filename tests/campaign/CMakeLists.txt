# Monte Carlo campaigns (sim/campaign, docs/campaigns.md). The unit test is pure Python; the
# end-to-end ones fly the Release fsw + sim pair many times (label scenario: Release only), each
# inside a network namespace of its own (the Dask scheduler's TCP stays in it; every run makes
# a further namespace of its own).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME campaign.units
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_units.py)
set_tests_properties(campaign.units PROPERTIES LABELS campaign TIMEOUT 120)
# The scenario files the runner writes are read by sim (fsw/config) without an error, and a
# campaign whose base scenario has an unknown key or table is refused before anything flies
# (in a namespace of its own: were the refusal missing, campaign.py would start its cluster).
add_test(NAME campaign.scenarios_load
         COMMAND ${CMAKE_SOURCE_DIR}/tests/ground/run_in_netns.sh ${FSW_DDS_CONFIG_FILE}
                 ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_scenarios.py
                 --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/scenarios_load)
set_tests_properties(campaign.scenarios_load PROPERTIES LABELS campaign TIMEOUT 180 SKIP_RETURN_CODE 77)

foreach(s ci worker_killed failed_runs resume faults)
  add_test(NAME campaign.${s}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/ground/run_in_netns.sh ${FSW_DDS_CONFIG_FILE}
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_campaign_runs.py
                   --bin ${CMAKE_BINARY_DIR}/bin --work ${CMAKE_CURRENT_BINARY_DIR}/${s} ${s})
  set_tests_properties(campaign.${s} PROPERTIES LABELS "campaign;scenario" TIMEOUT 300
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE DEPENDS campaign.units)
endforeach()
