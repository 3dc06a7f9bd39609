# tests for support: support regions per layer (S, T, C, E), gaps, the overhang rules, model sweep, end to end.
curvy_add_test(support_regions_tests SOURCES test_support_regions.cpp support_test_util.cpp
  LIBS curvy_support curvy_io)
curvy_add_test(support_models_tests SOURCES test_support_models.cpp support_test_util.cpp
  LIBS curvy_pipeline curvy_io curvy_analysis)
