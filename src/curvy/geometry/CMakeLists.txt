# geometry: integer 2D polygons and boolean/offset operations (Clipper 1), booleans
# culled by bounding boxes, uniform grids over 2D segments and 3D points, and rasters
# on a regular 2D grid.
add_library(curvy_geometry STATIC
  polygon.cpp
  polyline_clip.cpp
  culled_booleans.cpp
  polyline_segments.cpp
  raster_grid.cpp
  segment_grid.cpp
  crossing.cpp
  point_grid.cpp
)
target_link_libraries(curvy_geometry PUBLIC curvy_core PkgConfig::POLYCLIPPING)
