# io: mesh file readers and writers (STL, OBJ, PLY, 3MF).
add_library(curvy_io STATIC
  mesh_io.cpp
  stl.cpp
  obj.cpp
  ply.cpp
  threemf.cpp
  detail/reader_util.cpp
  detail/sniff.cpp
)
target_link_libraries(curvy_io PUBLIC curvy_mesh PRIVATE PkgConfig::LIBZIP PkgConfig::EXPAT)
