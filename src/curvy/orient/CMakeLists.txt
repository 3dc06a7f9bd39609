# orient: quality-aware build orientation (paper Sec. 3.3, eq. 1-2).
add_library(curvy_orient STATIC
  objective.cpp
  optimize.cpp
  convex_hull.cpp
  stable_poses.cpp
  pose_terms.cpp
  stable_search.cpp
)
target_link_libraries(curvy_orient PUBLIC curvy_mesh PRIVATE TBB::tbb)
