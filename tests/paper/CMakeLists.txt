# Paper-reproduction tests: numbers asserted against the papers' printed results.
# Every Cho2013Reference case runs the 2-orbit reference run in its own process: under the
# sanitizers 12-23 s each. One of them (Fig. 8) is the sanitizers' reference run; the others are
# long and run in Release only.
fsw_add_gtest(test_paper_cho2013 SOURCES test_cho2013_initial_state.cpp test_cho2013_reference_run.cpp
  LIBS sim_reference LABELS paper TIMEOUT 1200
  SHORT_TESTS Cho2013InitialState.* Cho2013Reference.Fig8FinalErrors)
