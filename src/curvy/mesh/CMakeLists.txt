# mesh: indexed triangle mesh, welding, validation/repair, placement on the bed.
add_library(curvy_mesh STATIC
  mesh.cpp
  validate.cpp
  placement.cpp
  overhang.cpp
)
target_link_libraries(curvy_mesh PUBLIC curvy_core)
