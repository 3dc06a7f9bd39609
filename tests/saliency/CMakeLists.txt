# saliency: mean curvature and Lee et al.'s saliency on constructed shapes and the bunny.
curvy_add_test(saliency_tests
  SOURCES test_saliency.cpp
  LIBS curvy_saliency curvy_io curvy_mesh)
