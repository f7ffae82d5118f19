# Flight-software I/O: CAN codec and transports (SocketCAN, loopback, CAN over LCM), the LCM
# bus layer and message validation.
add_library(fsw_io STATIC
  can_burst.cpp
  can_codec.cpp
  loopback_can.cpp
  socketcan_transport.cpp
  lcm_bus.cpp
  lcm_can_transport.cpp
  message_validation.cpp
  transport_factory.cpp
)
target_include_directories(fsw_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(fsw_io PUBLIC fsw_interfaces fsw_lcm_types PRIVATE project_warnings)
target_compile_options(fsw_io PRIVATE -fno-exceptions)
