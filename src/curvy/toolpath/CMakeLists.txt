# toolpath: support toolpaths: the baseline zigzag and the curvy zigzag
# (density and bidirectional fields, streamlines, joining). curvy/ holds the phases of
# the curvy pattern and of the joining (internal: nothing outside toolpath/ includes it).
add_library(curvy_toolpath STATIC
  zigzag.cpp
  density.cpp
  bidirectional_field.cpp
  streamlines.cpp
  connect_streamlines.cpp
  curvy_zigzag.cpp
  curvy/layer_fields.cpp
  curvy/place_layer.cpp
  curvy/stripes.cpp
  curvy/join_layer.cpp
  curvy/gap_teeth.cpp
  curvy/lone_stubs.cpp
  curvy/incremental.cpp
  curvy/chains.cpp
  curvy/connect_candidates.cpp
  curvy/connect_selection.cpp
  debug_pictures.cpp
  detail/grazing_cut.cpp
  detail/layer_parts.cpp
)
target_link_libraries(curvy_toolpath PUBLIC curvy_support curvy_path curvy_mesh curvy_geometry curvy_flags PRIVATE TBB::tbb Eigen3::Eigen)
# The pattern's inner loops (distance stamping, field sampling) take square roots by the
# million: without errno (never read here) GCC inlines and vectorises them. Results are
# unchanged (IEEE square root either way).
target_compile_options(curvy_toolpath PRIVATE -fno-math-errno)
