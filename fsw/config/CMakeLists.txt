# The scenario files (sim/scenarios/*.toml) parsed and validated once, for fsw, sim and the
# reference programs (start-up code: toml++, exceptions).
add_library(fsw_config STATIC scenario.cpp table_reader.cpp fleet_table.cpp fault_table.cpp known_keys.cpp)
# The accepted range of each physical number, with its reason.
target_sources(fsw_config PRIVATE ranges.cpp)
target_include_directories(fsw_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fsw_config PUBLIC fsw_interfaces PkgConfig::TOMLPP PRIVATE project_warnings)
