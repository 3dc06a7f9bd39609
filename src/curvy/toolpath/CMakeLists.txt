# toolpath: support toolpaths (connection, smoothing, baseline zigzag; the curvy pattern comes later).
add_library(curvy_toolpath STATIC
  zigzag.cpp
)
target_link_libraries(curvy_toolpath PUBLIC curvy_support curvy_path curvy_geometry curvy_flags PRIVATE TBB::tbb)
