# settings: the one schema of every key (default, unit, range, meaning), JSON files, overrides,
# the bundled profiles and the order the sources apply in.
add_library(curvy_settings STATIC
  settings.cpp
  schema.cpp
  profiles.cpp
)
target_link_libraries(curvy_settings PUBLIC curvy_core PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(curvy_settings PRIVATE CURVY_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
