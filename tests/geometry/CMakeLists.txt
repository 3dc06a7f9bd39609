# tests for geometry: polygons and offsets, the segment grid and its exact segment tests,
# polyline clipping, the raster grid, the bucket grid, arc length.
curvy_add_test(geometry_tests SOURCES test_arc_length.cpp test_polygon.cpp test_segment_grid.cpp test_polyline_clip.cpp test_raster_grid.cpp test_bucket_grid.cpp test_crossing.cpp LIBS curvy_geometry)
