# Golden digests of our own output on the shared models (README.md here).
curvy_add_test(golden_tests
  SOURCES test_goldens.cpp
  LIBS curvy_pipeline curvy_io)
target_compile_definitions(golden_tests PRIVATE CURVY_GOLDENS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
