# tests for path: rectilinear lines and their zigzag chaining on hand-made regions.
curvy_add_test(path_tests SOURCES test_path_helpers.cpp LIBS curvy_path)
