# The `curvy` command-line tool: arguments -> settings -> pipeline.
add_executable(curvy main.cpp)
target_link_libraries(curvy PRIVATE curvy_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(curvy PRIVATE CURVY_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
