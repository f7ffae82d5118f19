# Plant tests: initial state, integration accuracy, consistency with the law's model.
fsw_add_gtest(test_plant SOURCES test_plant.cpp LIBS sim_plant sim_reference fsw_executive LABELS plant TIMEOUT 120)
