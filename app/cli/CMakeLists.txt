# The `curvy` command-line tool: arguments -> settings -> pipeline. One file per command.
add_executable(curvy
  main.cpp
  common.cpp
  cmd_slice.cpp
  cmd_place.cpp
  cmd_config.cpp
  cmd_analyze.cpp
  cmd_preview.cpp
  cmd_orient.cpp
  cmd_saliency.cpp
  cmd_render.cpp
  cmd_inject.cpp
)
target_link_libraries(curvy PRIVATE curvy_pipeline curvy_flags CLI11::CLI11)
target_link_libraries(curvy PRIVATE curvy_orient curvy_saliency curvy_quality nlohmann_json::nlohmann_json)
target_link_libraries(curvy PRIVATE curvy_analysis)
target_link_libraries(curvy PRIVATE curvy_render)
target_link_libraries(curvy PRIVATE curvy_inject)
