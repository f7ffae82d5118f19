# Flight side of the ground link: SPSC queues between the control thread and a DDS publisher
# thread, the telecommand decoder/validator, and the topic/QoS definitions shared with ground/.
include(Dds)
# Pure part (no DDS calls): telecommand decoding and validation. Fuzzed and unit-tested alone.
add_library(fsw_telecommand STATIC telecommand.cpp)
target_include_directories(fsw_telecommand PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../..)
target_link_libraries(fsw_telecommand PUBLIC fsw_interfaces fsw_dds_types PRIVATE project_warnings)
target_compile_options(fsw_telecommand PRIVATE -fno-exceptions)

add_library(fsw_dds_bridge STATIC dds_bridge.cpp crl_watch.cpp match_watch.cpp topics.cpp link_security.cpp transport_security.cpp)
target_link_libraries(fsw_dds_bridge PUBLIC fsw_telecommand fsw_dds_types fsw_security Threads::Threads PRIVATE project_warnings)
target_compile_options(fsw_dds_bridge PRIVATE -fno-exceptions)

# The executive's ground port (fsw/interfaces/ground_port.hpp) over the bridge.
add_library(fsw_dds_executive_link STATIC executive_link.cpp)
target_link_libraries(fsw_dds_executive_link PUBLIC fsw_dds_bridge fsw_interfaces PRIVATE project_warnings)
target_compile_options(fsw_dds_executive_link PRIVATE -fno-exceptions)
