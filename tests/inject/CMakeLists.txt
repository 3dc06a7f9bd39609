# tests for inject: their G-code read, the support spliced in, stripped back, checked by meaning.
curvy_add_test(inject_tests
  SOURCES test_inject.cpp
  LIBS curvy_inject curvy_analysis)
target_compile_definitions(inject_tests PRIVATE CURVY_INJECT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(inject_tests curvy)
