# The documents stand on their own (tests/docs/check_docs.py): links and anchors, every
# "SPEC §N" names a section of docs/SPEC.md, every repository path named in docs and code
# comments exists, the preset lists name every preset. Label "unit".
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_check_selftest
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_selftest.py)
# No source file over 900 lines, no editor UI file over 600 (tests/docs/check_sizes.py).
add_test(NAME source_sizes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_sizes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_check docs_check_selftest source_sizes PROPERTIES LABELS unit)
