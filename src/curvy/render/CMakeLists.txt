# render: software pictures of a mesh with its quality field Q (and the faces
# that need support), for users to see what saliency and orientation did.
add_library(curvy_render STATIC
  render.cpp
)
target_link_libraries(curvy_render PUBLIC curvy_mesh)
