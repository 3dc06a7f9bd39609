# core: vectors, boxes, errors, progress/cancel, atomic file output, PNG files, timers.
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(curvy_core STATIC
  atomic_file.cpp
  temp_file.cpp
  png_file.cpp
)
target_link_libraries(curvy_core PUBLIC curvy_flags TBB::tbb PRIVATE PkgConfig::STB)
