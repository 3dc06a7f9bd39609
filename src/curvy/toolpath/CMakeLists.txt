# toolpath: support toolpaths: the baseline zigzag and the curvy zigzag
# (density and bidirectional fields, streamlines, joining).
add_library(curvy_toolpath STATIC
  zigzag.cpp
  density.cpp
  bidirectional_field.cpp
  streamlines.cpp
  connect_streamlines.cpp
  curvy_zigzag.cpp
  debug_pictures.cpp
  detail/raster.cpp
)
target_link_libraries(curvy_toolpath PUBLIC curvy_support curvy_path curvy_mesh curvy_geometry curvy_flags PRIVATE TBB::tbb)
