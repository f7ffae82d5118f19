# The fsw program (one process per follower).
add_executable(fsw fsw_main.cpp)
target_link_libraries(fsw PRIVATE fsw_executive fsw_dds_executive_link CLI11::CLI11 PkgConfig::TOMLPP Threads::Threads project_warnings)
