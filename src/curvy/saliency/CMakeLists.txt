# saliency: mesh saliency (Lee et al. 2005) as the starting quality field (paper Sec. 3.2).
add_library(curvy_saliency STATIC
  saliency.cpp
)
target_link_libraries(curvy_saliency PUBLIC curvy_mesh PRIVATE curvy_geometry TBB::tbb)
# The proxy's Gaussian sums carry `omp simd` reductions (no OpenMP runtime).
target_compile_options(curvy_saliency PRIVATE -fopenmp-simd)
