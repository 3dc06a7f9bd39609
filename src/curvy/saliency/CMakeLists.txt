# saliency: mesh saliency (Lee et al. 2005) as the starting quality field (paper Sec. 3.2).
add_library(curvy_saliency STATIC
  saliency.cpp
)
target_link_libraries(curvy_saliency PUBLIC curvy_mesh PRIVATE curvy_geometry TBB::tbb)
