# mesh: topology invariants over the shared models; welding, validation/repair,
# placement and ray casting on constructed meshes.
curvy_add_test(mesh_tests
  SOURCES test_topology.cpp test_validate.cpp test_placement.cpp test_raycast.cpp test_refine.cpp
  LIBS curvy_mesh curvy_io)
