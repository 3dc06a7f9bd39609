# mesh: indexed triangle mesh, its topology, welding, validation/repair, placement on the bed, ray casting, refinement under a brush.
add_library(curvy_mesh STATIC
  mesh.cpp
  topology.cpp
  validate.cpp
  placement.cpp
  overhang.cpp
  raycast.cpp
  refine.cpp
)
target_link_libraries(curvy_mesh PUBLIC curvy_core)
