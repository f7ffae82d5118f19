# The fsw's configuration from a scenario file (fsw_config.*), and the fsw program (one process
# per follower).
add_library(fsw_app_config STATIC fsw_config.cpp)
target_include_directories(fsw_app_config PUBLIC ${CMAKE_SOURCE_DIR}/fsw)
target_link_libraries(fsw_app_config PUBLIC fsw_executive fsw_config PRIVATE project_warnings)

add_executable(fsw fsw_main.cpp)
target_link_libraries(fsw PRIVATE fsw_app_config fsw_executive fsw_dds_executive_link CLI11::CLI11 Threads::Threads
                      project_warnings)
