# render: quality pictures (colours at known pixels, z-buffer, overhang colour, PNG) and `curvy render`.
pkg_check_modules(STB_TEST REQUIRED IMPORTED_TARGET stb)
curvy_add_test(render_tests
  SOURCES test_render.cpp
  LIBS curvy_render PkgConfig::STB_TEST)
curvy_add_test(render_cli_tests
  SOURCES test_render_cli.cpp
  LIBS curvy_render curvy_io PkgConfig::STB_TEST)
add_dependencies(render_cli_tests curvy)
