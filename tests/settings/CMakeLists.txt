curvy_add_test(test_settings SOURCES test_settings.cpp LIBS curvy_settings)
