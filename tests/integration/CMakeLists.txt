curvy_add_test(test_integration SOURCES test_end_to_end.cpp test_cli.cpp test_cli_files.cpp test_cli_hostile.cpp LIBS curvy_pipeline nlohmann_json::nlohmann_json)
add_dependencies(test_integration curvy)
