# orient: eq. 1-2 objective vs an explicit reference, known optima, grid comparison.
curvy_add_test(orient_tests
  SOURCES test_orient.cpp
  LIBS curvy_orient curvy_saliency curvy_io curvy_pipeline)
curvy_add_test(orient_cli_tests
  SOURCES test_orient_cli.cpp
  LIBS curvy_orient curvy_quality curvy_pipeline nlohmann_json::nlohmann_json)
add_dependencies(orient_cli_tests curvy)
curvy_add_test(stable_poses_tests
  SOURCES test_stable_poses.cpp
  LIBS curvy_orient curvy_io)
