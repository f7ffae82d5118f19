# Fuzz targets for the CAN and LCM decoders. With clang (and libFuzzer), run_libfuzzer.sh builds
# them with -fsanitize=fuzzer and runs each for a bounded time; with any compiler, the same
# targets also run under a seeded stand-alone driver (fuzz_smoke_*).
foreach(t can_decode lcm_decode)
  add_executable(fuzz_smoke_${t} fuzz_${t}.cpp fuzz_driver.cpp)
  target_link_libraries(fuzz_smoke_${t} PRIVATE fsw_io project_warnings)
  add_test(NAME fuzz_smoke_${t} COMMAND fuzz_smoke_${t} 200000)
  set_tests_properties(fuzz_smoke_${t} PROPERTIES TIMEOUT 300 LABELS fuzz)
endforeach()
add_test(NAME fuzz_libfuzzer_bounded
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_libfuzzer.sh 20
                 ${CMAKE_BINARY_DIR}/fsw/interfaces/lcmgen ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer)
# Builds its own -fsanitize=fuzzer,address targets: once (Release preset) is enough.
set_tests_properties(fuzz_libfuzzer_bounded PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS "fuzz;long")
