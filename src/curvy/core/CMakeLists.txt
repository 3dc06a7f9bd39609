# core: vectors, boxes, errors, progress/cancel, atomic file output, timers.
add_library(curvy_core STATIC
  atomic_file.cpp
)
target_link_libraries(curvy_core PUBLIC curvy_flags TBB::tbb)
