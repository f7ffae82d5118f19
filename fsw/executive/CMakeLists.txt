# Flight executive: rate groups, modes, thruster allocation, the GNC cycle and the I/O loop.
find_package(Threads REQUIRED)
add_library(fsw_executive STATIC
  allocation.cpp
  modes.cpp
  rate_groups.cpp
  actuation.cpp
  modes/keep_mode.cpp
  modes/reconfig_mode.cpp
  gnc_cycle.cpp
  executive.cpp
)
target_include_directories(fsw_executive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fsw_executive PUBLIC fsw_io fsw_gnc fsw_gnc_reconfiguration PRIVATE project_warnings)
target_compile_options(fsw_executive PRIVATE -fno-exceptions)
