# geometry: integer 2D polygons and boolean/offset operations (Clipper 1).
add_library(curvy_geometry STATIC
  polygon.cpp
)
target_link_libraries(curvy_geometry PUBLIC curvy_core PkgConfig::POLYCLIPPING)
