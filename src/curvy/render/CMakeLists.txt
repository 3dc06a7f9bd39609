# render: software pictures of a mesh with its quality field Q (and the faces
# that need support), for users to see what saliency and orientation did.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(curvy_render STATIC
  render.cpp
)
target_link_libraries(curvy_render PUBLIC curvy_mesh PRIVATE PkgConfig::STB)
