# io: readers against independently written files, round trips, the shared
# model suite, and truncation/corruption fuzzing.
# lib3mf (test only) writes 3MF packages independently of our reader and is the
# reference reader the new one is compared with (test_3mf.cpp).
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
curvy_add_test(io_tests
  SOURCES test_readers.cpp test_ply_quality.cpp test_sniff.cpp test_3mf.cpp test_3mf_reader.cpp lib3mf_reference.cpp test_models.cpp test_fuzz.cpp
  LIBS curvy_io PkgConfig::LIB3MF PkgConfig::LIBZIP)
