# quality: the editable quality field Q (paper Sec. 3.2), its sources, PLY and project files.
add_library(curvy_quality STATIC
  quality_field.cpp
  detail/planar_region.cpp
  quality_io.cpp
)
target_link_libraries(curvy_quality PUBLIC curvy_mesh curvy_settings
  PRIVATE curvy_io curvy_saliency nlohmann_json::nlohmann_json)
