# Flight executive: rate groups, modes and their laws, thruster allocation, the GNC cycle, the
# ground-link handling (over interfaces/ground_port.hpp) and the I/O loop.
find_package(Threads REQUIRED)
add_library(fsw_executive STATIC
  allocation.cpp
  modes.cpp
  rate_groups.cpp
  actuation.cpp
  modes/keep_mode.cpp
  modes/reconfig_mode.cpp
  gnc_cycle.cpp
  ground_service.cpp
  executive.cpp
)
target_include_directories(fsw_executive PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fsw_executive PUBLIC fsw_io fsw_gnc fsw_gnc_reconfiguration fsw_telecommand PRIVATE project_warnings)
target_compile_options(fsw_executive PRIVATE -fno-exceptions)
