# Curvy Studio: the Document without a window, and scripted sessions under Xvfb.
pkg_check_modules(STB_STUDIO_TEST REQUIRED IMPORTED_TARGET stb)
curvy_add_test(studio_document_tests
  SOURCES test_document.cpp
  LIBS curvy_studio_core curvy_io)
curvy_add_test(studio_tests
  SOURCES test_studio.cpp
  LIBS curvy_io curvy_gcode PkgConfig::STB_STUDIO_TEST nlohmann_json::nlohmann_json)
target_compile_definitions(studio_tests PRIVATE CURVY_STUDIO_PATH="$<TARGET_FILE:curvy-studio>")
add_dependencies(studio_tests curvy-studio)
