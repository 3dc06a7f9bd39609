# tests for toolpath: the baseline zigzag support pattern and the curvy zigzag.
curvy_add_test(toolpath_tests SOURCES test_zigzag.cpp test_grazing_cut.cpp test_quality_slabs.cpp LIBS curvy_toolpath)
# The curvy pattern on synthetic layers: field, streamlines, joining.
curvy_add_test(curvy_pattern_tests SOURCES test_curvy_field.cpp test_curvy_streamlines.cpp test_curvy_connect.cpp
  test_curvy_stripes.cpp LIBS curvy_toolpath)
# The curvy pattern on the shared models, end to end, and density from Q.
curvy_add_test(curvy_models_tests SOURCES test_curvy_models.cpp test_curvy_density.cpp
  LIBS curvy_pipeline curvy_io curvy_analysis)
