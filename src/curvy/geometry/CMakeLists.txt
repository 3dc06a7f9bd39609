# geometry: integer 2D polygons and boolean/offset operations (Clipper 1), booleans
# culled by bounding boxes, and uniform grids over 2D segments and 3D points.
add_library(curvy_geometry STATIC
  polygon.cpp
  polyline_clip.cpp
  culled_booleans.cpp
  segment_grid.cpp
  point_grid.cpp
)
target_link_libraries(curvy_geometry PUBLIC curvy_core PkgConfig::POLYCLIPPING)
