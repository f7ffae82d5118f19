# Executive tests: allocation, modes, rate groups, the GNC cycle's fault responses, and the
# zero-allocation proof of the control path.
fsw_add_gtest(test_executive SOURCES test_executive.cpp LIBS fsw_executive sim_plant sim_reference LABELS executive TIMEOUT 120)
fsw_add_gtest(test_no_alloc SOURCES test_no_alloc.cpp LIBS fsw_executive sim_plant sim_reference LABELS executive TIMEOUT 120)
fsw_add_gtest(test_executive_loop SOURCES test_executive_loop.cpp LIBS fsw_executive sim_plant sim_reference LABELS executive TIMEOUT 120)
