# io: readers against independently written files, round trips, the shared
# model suite, and truncation/corruption fuzzing.
curvy_add_test(io_tests
  SOURCES test_readers.cpp test_3mf.cpp test_models.cpp test_fuzz.cpp
  LIBS curvy_io PkgConfig::LIB3MF)
