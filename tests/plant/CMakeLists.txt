# Plant tests: initial state, integration accuracy, consistency with the law's model.
fsw_add_gtest(test_plant SOURCES test_plant.cpp LIBS sim_plant sim_reference fsw_executive LABELS plant TIMEOUT 120)
# The fleet's placement (PCO phases, nested radii, explicit states, pointing at the leader),
# per-follower noise seeds and the inter-follower safety record.
fsw_add_gtest(test_fleet_plant SOURCES test_fleet_plant.cpp LIBS sim_fleet fsw_executive LABELS plant TIMEOUT 120)
# The stuck thrusters of [[faults]], open loop: the impulse a fault removes or adds and the
# follower's delta-v against the commands (sim/app/fault_injector.hpp).
fsw_add_gtest(test_thruster_faults SOURCES test_thruster_faults.cpp LIBS sim_fleet LABELS plant TIMEOUT 60)
# The check of the fsw statuses the plant reads from the bus: field ranges and the lockstep
# window (sim/app/status_check.hpp).
fsw_add_gtest(test_status_check SOURCES test_status_check.cpp LIBS sim_fleet LABELS plant TIMEOUT 60)
