# I/O tests: CAN codec, transports, LCM layer, message validation, DBC cross-check.
set(_io_inc ${CMAKE_CURRENT_SOURCE_DIR}/../../fsw)
fsw_add_gtest(test_io_can_codec SOURCES test_can_codec.cpp LIBS fsw_io LABELS io TIMEOUT 60)
fsw_add_gtest(test_io_loopback_can SOURCES test_loopback_can.cpp LIBS fsw_io LABELS io TIMEOUT 60)
fsw_add_gtest(test_io_socketcan SOURCES test_socketcan.cpp LIBS fsw_io LABELS io can TIMEOUT 60)
fsw_add_gtest(test_io_lcm SOURCES test_lcm_messages.cpp LIBS fsw_io LABELS io lcm TIMEOUT 60)
fsw_add_gtest(test_io_can_burst SOURCES test_can_burst.cpp LIBS fsw_io LABELS io lcm TIMEOUT 60)

add_executable(can_codec_vectors can_codec_vectors.cpp)
target_link_libraries(can_codec_vectors PRIVATE fsw_io project_warnings)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME io_dbc_matches_codec_cantools
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc.py ${FSW_DBC_FILE}
                   $<TARGET_FILE:can_codec_vectors>)
  set_tests_properties(io_dbc_matches_codec_cantools PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS io)
endif()
