# mesh: welding, validation/repair and placement on constructed meshes.
curvy_add_test(mesh_tests
  SOURCES test_validate.cpp test_placement.cpp
  LIBS curvy_mesh)
