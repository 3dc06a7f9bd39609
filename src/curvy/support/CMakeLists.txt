# support: where supports go, layer by layer (overhangs, S^i, T^{i+1}, C^i, E^i; paper Sec. 3.4).
add_library(curvy_support STATIC
  support_regions.cpp
)
target_link_libraries(curvy_support PUBLIC curvy_slicing curvy_geometry curvy_flags PRIVATE TBB::tbb)
