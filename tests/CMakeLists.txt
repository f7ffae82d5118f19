include(GoogleTest)

# Test labels. Each test carries the label of its area (unit, io, executive, plant, paper,
# reconfiguration, sil, vm, fuzz, ground, campaign, bench, docs), plus, where it applies:
#   long      takes minutes (long SIL scenarios, long reference runs, bounded libFuzzer runs):
#             runs once, in the Release preset
#   scenario  an end-to-end scenario of several programs (the ground scenarios): Release only
# The asan test preset (CMakePresets.json) excludes the labels long, scenario, bench and vm;
# everything else runs under both presets (docs/testing.md).

# fsw_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s]
#               [LONG_TESTS <gtest pattern>... | SHORT_TESTS <gtest pattern>...])
# LONG_TESTS: the test cases matching these patterns (Suite.Name, '*' wildcards) get the label
# long as well; SHORT_TESTS: every test case but these gets it.
# The labels are set by a small CTest include file on the discovered test names:
# gtest_discover_tests(PROPERTIES LABELS "a;b") would split the list and keep only "a".
function(fsw_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS;LONG_TESTS;SHORT_TESTS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main test_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/sim)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  if(T_LONG_TESTS AND T_SHORT_TESTS)
    message(FATAL_ERROR "fsw_add_gtest(${name}): LONG_TESTS or SHORT_TESTS, not both")
  endif()
  if(T_LONG_TESTS OR T_SHORT_TESTS)
    list(JOIN T_LONG_TESTS ":" long)
    list(JOIN T_SHORT_TESTS ":" short)
    if(T_LONG_TESTS)
      set(short "-${long}")
    else()
      set(long "-${short}")
    endif()
    gtest_discover_tests(${name} TEST_FILTER "${short}" TEST_LIST ${name}_short_tests
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
    gtest_discover_tests(${name} TEST_FILTER "${long}" TEST_LIST ${name}_long_tests
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    gtest_discover_tests(${name} TEST_LIST ${name}_all_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
  # Unset lists are empty: only the lists of the calls above are ever filled.
  set(script "")
  foreach(kind short long all)
    if(kind STREQUAL "long")
      set(l ${T_LABELS} long)
    else()
      set(l ${T_LABELS})
    endif()
    if(l)
      string(APPEND script "foreach(t IN LISTS ${name}_${kind}_tests)\n"
                           "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${l}\")\n"
                           "endforeach()\n")
    endif()
  endforeach()
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file} "${script}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endfunction()

# fsw_count_allocations(<target>): counting operator new/delete (allocation_counter.hpp) and a
# count of every malloc call from the program's own objects (malloc_counter.hpp).
function(fsw_count_allocations target)
  target_sources(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support/allocation_counter.cpp
                                   ${CMAKE_SOURCE_DIR}/tests/support/malloc_counter.cpp)
  target_link_options(${target} PRIVATE -Wl,--wrap=malloc)
endfunction()

# Benchmarks (Google Benchmark programs, not tests) are built by default; the asan preset turns
# them off (FSW_BUILD_BENCHMARKS=OFF): sanitizer timings mean nothing. Any target linking
# benchmark::benchmark counts, wherever it is defined.
option(FSW_BUILD_BENCHMARKS "Build the Google Benchmark programs with the default target" ON)
function(fsw_exclude_benchmarks dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      get_target_property(libs ${t} LINK_LIBRARIES)
      if(libs AND "benchmark::benchmark" IN_LIST libs)
        set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL TRUE)
      endif()
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    fsw_exclude_benchmarks(${d})
  endforeach()
endfunction()
if(NOT FSW_BUILD_BENCHMARKS)
  # At the end of the top-level directory, when every target exists.
  cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL fsw_exclude_benchmarks ${CMAKE_SOURCE_DIR})
endif()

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
add_subdirectory(campaign)
# README.md and docs/*.md against the tree: the paths, options and test names they cite.
add_subdirectory(docs)
