# The docs cite what exists: repository paths, the programs' options (their --help), ctest names
# (ctest -N of this tree). A few seconds; needs the programs built, like every test.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_references.py
    --root ${CMAKE_SOURCE_DIR} --bin $<TARGET_FILE_DIR:sim> --build ${CMAKE_BINARY_DIR}
    --ctest ${CMAKE_CTEST_COMMAND})
add_test(NAME docs.references_resolve
         COMMAND ${_check} --allow ${CMAKE_CURRENT_SOURCE_DIR}/allowed_references.txt)
# The checker itself: a doc with one stale path, option, test name and key gives exactly those four.
add_test(NAME docs.references_checker_reports_stale COMMAND ${_check} --self-test)
set_tests_properties(docs.references_resolve docs.references_checker_reports_stale
                     PROPERTIES LABELS docs TIMEOUT 60)
