# path: the toolpath model (roles, extrusion paths, layers) and the path helpers
# (rectilinear lines, zigzag chaining along the boundary) that print, toolpath and gcode share.
add_library(curvy_path STATIC
  toolpaths.cpp
  path_helpers.cpp
)
target_link_libraries(curvy_path PUBLIC curvy_geometry)
