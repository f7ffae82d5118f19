# Tests that need a real SocketCAN bus, run inside a qemu guest (tests/vm/run_in_vm.sh) because
# the CI kernel has no CAN. They report SKIP (exit 77) where qemu or the kernel image is missing.
set(FSW_RUN_IN_VM ${CMAKE_CURRENT_SOURCE_DIR}/run_in_vm.sh CACHE INTERNAL "qemu vcan harness")
if(TARGET test_io_socketcan)
  add_test(NAME vm_socketcan_transport
           COMMAND ${FSW_RUN_IN_VM} --timeout 400 -- $<TARGET_FILE:test_io_socketcan>)
  set_tests_properties(vm_socketcan_transport PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 480
                       LABELS "vm;can" RUN_SERIAL TRUE)
endif()

# Lockstep SIL on SocketCAN vcan0 inside the guest, candump log decoded against the DBC.
find_package(Python3 COMPONENTS Interpreter)
if(TARGET fsw AND TARGET sim AND Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.executable)"
                  OUTPUT_VARIABLE _py_real OUTPUT_STRIP_TRAILING_WHITESPACE)
  add_test(NAME vm_sil_socketcan_candump
           COMMAND ${FSW_RUN_IN_VM} --timeout 600 -- ${CMAKE_CURRENT_SOURCE_DIR}/sil_socketcan_in_vm.sh
                   $<TARGET_FILE_DIR:fsw> ${CMAKE_CURRENT_BINARY_DIR}/sil_socketcan ${_py_real} 300)
  set_tests_properties(vm_sil_socketcan_candump PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 700
                       LABELS "vm;can;sil" RUN_SERIAL TRUE)
  # Three followers, one fsw and one bus each (vcan0, vcan2, vcan3), each bus decoded alone.
  add_test(NAME vm_sil_socketcan_fleet
           COMMAND ${FSW_RUN_IN_VM} --timeout 600 -- ${CMAKE_CURRENT_SOURCE_DIR}/sil_socketcan_in_vm.sh
                   $<TARGET_FILE_DIR:fsw> ${CMAKE_CURRENT_BINARY_DIR}/sil_socketcan_fleet ${_py_real} 100 3)
  set_tests_properties(vm_sil_socketcan_fleet PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 700
                       LABELS "vm;can;sil;fleet" RUN_SERIAL TRUE)
endif()
