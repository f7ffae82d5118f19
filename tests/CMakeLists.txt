include(GoogleTest)

# fsw_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
function(fsw_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main project_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/sim)
  # GCC 12 reports false positives from inlined Boost.Odeint and Eigen dynamic-size code that
  # the tests use as independent references; the flight code keeps these warnings on.
  target_compile_options(${name} PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized -Wno-null-dereference)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

add_subdirectory(unit)
add_subdirectory(paper)
add_subdirectory(bench)
# SIL: I/O, executive, plant, lockstep SIL, VM (vcan) harness and fuzz targets.
add_subdirectory(io)
add_subdirectory(vm)
