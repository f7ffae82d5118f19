include(GoogleTest)

# fsw_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s])
function(fsw_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main test_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/sim)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

# fsw_count_allocations(<target>): counting operator new/delete (allocation_counter.hpp) and a
# count of every malloc call from the program's own objects (malloc_counter.hpp).
function(fsw_count_allocations target)
  target_sources(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/allocation_counter.cpp
                                   ${CMAKE_SOURCE_DIR}/tests/support/malloc_counter.cpp)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc)
endfunction()

add_subdirectory(unit)
add_subdirectory(config)
add_subdirectory(paper)
add_subdirectory(bench)
# SIL: I/O, executive, plant, lockstep SIL, VM (vcan) harness and fuzz targets.
add_subdirectory(io)
add_subdirectory(vm)
add_subdirectory(plant)
add_subdirectory(executive)
add_subdirectory(sil)
add_subdirectory(fuzz)
add_subdirectory(reconfiguration)
add_subdirectory(ground)
