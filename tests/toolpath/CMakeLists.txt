# tests for toolpath: the baseline zigzag support pattern.
curvy_add_test(toolpath_tests SOURCES test_zigzag.cpp LIBS curvy_toolpath)
