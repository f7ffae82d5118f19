# Paper-reproduction tests: numbers asserted against the papers' printed results.
fsw_add_gtest(test_paper_cho2013 SOURCES test_cho2013_initial_state.cpp test_cho2013_reference_run.cpp
  LIBS sim_reference LABELS paper TIMEOUT 1200)
