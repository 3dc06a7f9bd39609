# tests for analysis: support figures on hand-made G-code with answers known by hand,
# on PrusaSlicer's and CuraEngine's output, and the layer preview's pixels.
pkg_check_modules(STB_TEST REQUIRED IMPORTED_TARGET stb)
curvy_add_test(analysis_tests
  SOURCES test_support_analysis.cpp test_preview.cpp test_analysis_stability.cpp
  LIBS curvy_analysis PkgConfig::STB_TEST)
target_compile_definitions(analysis_tests PRIVATE
  CURVY_ANALYSIS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
curvy_add_test(analysis_cli_tests
  SOURCES test_analysis_cli.cpp
  LIBS nlohmann_json::nlohmann_json PkgConfig::STB_TEST)
target_compile_definitions(analysis_cli_tests PRIVATE
  CURVY_ANALYSIS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(analysis_cli_tests curvy)
