# The fleet scaling benchmark (a program, not a test): sim/bench/fleet_scaling.py runs the SIL
# at N = 1, 2, 4, 8, 16 followers and lcm-round-trip, the bare LCM round trip between two
# processes that is the floor of a lockstep step (docs/sil.md).
add_executable(lcm-round-trip lcm_round_trip.cpp)
target_link_libraries(lcm-round-trip PRIVATE fsw_io fsw_lcm_types CLI11::CLI11 project_warnings)
