# settings: the one schema of every key (default, unit, range, meaning), JSON files, overrides.
add_library(curvy_settings STATIC
  settings.cpp
  schema.cpp
)
target_link_libraries(curvy_settings PUBLIC curvy_core PRIVATE nlohmann_json::nlohmann_json)
