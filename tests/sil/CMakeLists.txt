# Lockstep SIL tests (fsw + sim processes in a private network namespace).
set(_sil_out ${CMAKE_CURRENT_BINARY_DIR}/out)
fsw_add_gtest(test_sil SOURCES test_sil.cpp LIBS fsw_lcm_types nlohmann_json::nlohmann_json LABELS sil TIMEOUT 1500)
target_compile_definitions(test_sil PRIVATE
  FSW_SIL_RUN="${CMAKE_CURRENT_SOURCE_DIR}/sil_run.sh"
  FSW_BIN_DIR="$<TARGET_FILE_DIR:fsw>"
  FSW_SIL_OUT_DIR="${_sil_out}"
  FSW_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/sim/scenarios")
add_dependencies(test_sil fsw sim)
