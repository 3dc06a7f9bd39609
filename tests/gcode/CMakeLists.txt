# tests for gcode: the time estimate, the writer (checked by reading its output
# back) and the reader (ours, PrusaSlicer's and CuraEngine's output, corrupted input).
curvy_add_test(gcode_tests
  SOURCES test_estimate.cpp test_writer.cpp test_reader.cpp
  LIBS curvy_gcode)
target_compile_definitions(gcode_tests PRIVATE
  CURVY_GCODE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
