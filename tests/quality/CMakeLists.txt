# quality: brush, fill, undo/redo, PLY and project round trips, quality sources.
curvy_add_test(quality_tests
  SOURCES test_quality.cpp
  LIBS curvy_quality curvy_io)
