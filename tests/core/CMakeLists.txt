curvy_add_test(test_core SOURCES test_atomic_file.cpp test_polygon.cpp LIBS curvy_core curvy_geometry)
