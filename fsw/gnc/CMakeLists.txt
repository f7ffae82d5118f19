# GNC library: pure math, no I/O, fixed-size Eigen, no heap, no exceptions.
# EIGEN_RUNTIME_NO_MALLOC is public so that tests can forbid Eigen heap use at run time.
set(FSW_GNC_SOURCES
  orbit/earth_gravity.cpp
  orbit/hill_frame.cpp
  attitude/quaternion.cpp
  formation_keeping/orbit_constraints.cpp
  formation_keeping/attitude_constraints.cpp
  formation_keeping/control_law.cpp
  formation_keeping/formation_keeping.cpp
  formation_keeping/hold_predictor.cpp
  formation_keeping/pd_reference.cpp
)
list(TRANSFORM FSW_GNC_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
# Also built once more, with assertions on, by the allocation test (tests/unit).
set(FSW_GNC_SOURCES ${FSW_GNC_SOURCES} CACHE INTERNAL "GNC library sources")
add_library(fsw_gnc STATIC ${FSW_GNC_SOURCES})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reconfiguration/CMakeLists.txt)
  add_subdirectory(reconfiguration)
endif()
target_include_directories(fsw_gnc PUBLIC ${CMAKE_SOURCE_DIR}/fsw)
target_link_libraries(fsw_gnc PUBLIC Eigen3::Eigen PRIVATE project_warnings)
target_compile_definitions(fsw_gnc PUBLIC EIGEN_RUNTIME_NO_MALLOC EIGEN_NO_DEBUG)
target_compile_options(fsw_gnc PRIVATE -fno-exceptions)
