# gcode: writer (stream sink), time estimate, reader, statistics.
add_library(curvy_gcode STATIC
  writer.cpp
  estimate.cpp
  reader.cpp
  stats.cpp
)
target_link_libraries(curvy_gcode PUBLIC curvy_path)
