# Interface definitions shared by the flight software, the SIL plant and ground tools:
#   can/formation.dbc     the follower's CAN bus (mirrored by can_bus.hpp)
#   lcm/*.lcm             LCM message types (C code generated at build time by lcm-gen)
#   thruster_layout.hpp   thruster geometry shared by the allocator and the plant
find_program(LCM_GEN lcm-gen REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm.h REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)

set(FSW_LCM_TYPES sensor_t fsw_status_t can_frame_t can_burst_t)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(_lcm_files)
set(_gen_src)
foreach(t IN LISTS FSW_LCM_TYPES)
  list(APPEND _lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${t}.lcm)
  list(APPEND _gen_src ${_gen_dir}/formation_${t}.c)
endforeach()
add_custom_command(
  OUTPUT ${_gen_src}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
  COMMAND ${LCM_GEN} -c --c-no-pubsub --c-cpath ${_gen_dir} --c-hpath ${_gen_dir} ${_lcm_files}
  DEPENDS ${_lcm_files}
  COMMENT "lcm-gen: formation message types"
  VERBATIM)

# Generated code: compiled without the project's warning set (it is not ours to fix).
add_library(fsw_lcm_types STATIC ${_gen_src})
target_include_directories(fsw_lcm_types SYSTEM PUBLIC ${_gen_dir} ${LCM_INCLUDE_DIR})
target_link_libraries(fsw_lcm_types PUBLIC ${LCM_LIBRARY})
set_target_properties(fsw_lcm_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(fsw_interfaces INTERFACE)
target_include_directories(fsw_interfaces INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FSW_DBC_FILE ${CMAKE_CURRENT_SOURCE_DIR}/can/formation.dbc CACHE INTERNAL "follower CAN DBC")
