# print: the object's own toolpaths (perimeters, skins, infill, bridges, skirt).
add_library(curvy_print STATIC
  object_print.cpp
  perimeters.cpp
  skins.cpp
  infill.cpp
  ordering.cpp
  detail/geom.cpp
)
target_link_libraries(curvy_print PUBLIC curvy_slicing curvy_path curvy_geometry PRIVATE TBB::tbb)
