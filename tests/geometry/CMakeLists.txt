# tests for geometry: the segment grid's exact segment tests.
curvy_add_test(geometry_tests SOURCES test_segment_grid.cpp LIBS curvy_geometry)
