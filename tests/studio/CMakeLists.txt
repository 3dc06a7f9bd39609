# Curvy Studio: the Document without a window, and scripted sessions under Xvfb.
pkg_check_modules(STB_STUDIO_TEST REQUIRED IMPORTED_TARGET stb)
curvy_add_test(studio_document_tests
  SOURCES test_document.cpp
  LIBS curvy_studio_core curvy_io curvy_inject)
target_compile_definitions(studio_document_tests PRIVATE CURVY_INJECT_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/inject/data")
# One ctest entry for the whole binary: its tests share one scripted session
# (SetUpTestSuite), which per-test discovery would start once per test.
add_executable(studio_tests test_studio.cpp test_studio_orient.cpp)
target_link_libraries(studio_tests PRIVATE curvy_test_support curvy_io curvy_gcode curvy_pipeline PkgConfig::STB_STUDIO_TEST
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(studio_tests PRIVATE CURVY_STUDIO_PATH="$<TARGET_FILE:curvy-studio>")
add_dependencies(studio_tests curvy-studio curvy)
add_test(NAME studio_tests COMMAND studio_tests)
# xvfb-run -a picks a free display by its lock files: two started at once can pick the
# same one, so the Xvfb sessions run one binary at a time.
set_tests_properties(studio_tests PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb)

# Work is never lost, settings per model, painting feel and live feedback: scripted
# sessions (and an xdotool drag) in the real window.
add_executable(studio_trust_tests test_studio_trust.cpp)
target_link_libraries(studio_trust_tests PRIVATE curvy_test_support curvy_io curvy_quality PkgConfig::STB_STUDIO_TEST
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(studio_trust_tests PRIVATE CURVY_STUDIO_PATH="$<TARGET_FILE:curvy-studio>")
add_dependencies(studio_trust_tests curvy-studio)
add_test(NAME studio_trust_tests COMMAND studio_trust_tests)
set_tests_properties(studio_trust_tests PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb)

# What the window shows: the planar fill on thin triangles, the capped cut, colours, the
# panel in a small window, and the built-in file dialog driven with the keyboard.
add_executable(studio_view_tests test_studio_view.cpp)
target_link_libraries(studio_view_tests PRIVATE curvy_test_support curvy_io PkgConfig::STB_STUDIO_TEST
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(studio_view_tests PRIVATE CURVY_STUDIO_PATH="$<TARGET_FILE:curvy-studio>")
add_dependencies(studio_view_tests curvy-studio)
add_test(NAME studio_view_tests COMMAND studio_view_tests)
set_tests_properties(studio_view_tests PROPERTIES TIMEOUT 600 RESOURCE_LOCK xvfb)
