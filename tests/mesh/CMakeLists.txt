# mesh: welding, validation/repair, placement and ray casting on constructed meshes.
curvy_add_test(mesh_tests
  SOURCES test_validate.cpp test_placement.cpp test_raycast.cpp
  LIBS curvy_mesh)
