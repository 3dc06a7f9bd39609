# pipeline: settings -> stage options, and the named steps mesh -> G-code.
add_library(curvy_pipeline STATIC
  options.cpp
  orient_report.cpp
  orient_step.cpp
  slice_job.cpp
  session.cpp
  curvy_work.cpp
  support_figures.cpp
)
target_link_libraries(curvy_pipeline PUBLIC curvy_settings curvy_io curvy_slicing curvy_print curvy_gcode
  curvy_support curvy_toolpath
  nlohmann_json::nlohmann_json)
target_link_libraries(curvy_pipeline PUBLIC curvy_orient curvy_saliency curvy_quality)
