# The fsw program (one process per follower).
add_executable(fsw fsw_main.cpp fsw_config.cpp)
target_link_libraries(fsw PRIVATE fsw_executive fsw_dds_executive_link CLI11::CLI11 fsw_config Threads::Threads project_warnings)
target_include_directories(fsw PRIVATE ${CMAKE_SOURCE_DIR}/fsw)
