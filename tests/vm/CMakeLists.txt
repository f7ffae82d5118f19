# Tests that need a real SocketCAN bus, run inside a qemu guest (tests/vm/run_in_vm.sh) because
# the CI kernel has no CAN. They report SKIP (exit 77) where qemu or the kernel image is missing.
set(FSW_RUN_IN_VM ${CMAKE_CURRENT_SOURCE_DIR}/run_in_vm.sh CACHE INTERNAL "qemu vcan harness")
if(TARGET test_io_socketcan)
  add_test(NAME vm_socketcan_transport
           COMMAND ${FSW_RUN_IN_VM} --timeout 400 -- $<TARGET_FILE:test_io_socketcan>)
  set_tests_properties(vm_socketcan_transport PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 480
                       LABELS "vm;can" RUN_SERIAL TRUE)
endif()
