# analysis: printability figures of a G-code's supports (bridging spans, crossing
# angles, spacing, support inside the object) and layer pictures (PNG/SVG).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(curvy_analysis STATIC
  layer_paths.cpp
  support_analysis.cpp
  report.cpp
  preview.cpp
)
target_link_libraries(curvy_analysis PUBLIC curvy_gcode curvy_geometry nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::STB)
