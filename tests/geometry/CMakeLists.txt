# tests for geometry: the segment grid's exact segment tests, polyline clipping.
curvy_add_test(geometry_tests SOURCES test_segment_grid.cpp test_polyline_clip.cpp test_raster_grid.cpp LIBS curvy_geometry)
