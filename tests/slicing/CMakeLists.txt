curvy_add_test(test_slicing SOURCES test_slicer.cpp test_slicer_models.cpp LIBS curvy_slicing curvy_io)
