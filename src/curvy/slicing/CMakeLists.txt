# slicing: mesh -> per-layer polygons (the double -> integer boundary).
add_library(curvy_slicing STATIC
  slicer.cpp
)
target_link_libraries(curvy_slicing PUBLIC curvy_mesh curvy_geometry PRIVATE TBB::tbb)
