# inject: Curvy's supports spliced into another slicer's G-code (`curvy inject`).
add_library(curvy_inject STATIC
  their_gcode.cpp
  support_block.cpp
  totals.cpp
  inject.cpp
  replace.cpp
)
target_link_libraries(curvy_inject PUBLIC curvy_pipeline curvy_gcode curvy_support curvy_toolpath curvy_io
  curvy_quality curvy_flags)
