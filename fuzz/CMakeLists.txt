# libFuzzer targets, one per reader (clang only; configure with
# -DCURVY_FUZZ=ON -DCURVY_SANITIZE=address,undefined,fuzzer-no-link, as bench/fuzz does).
# Seeds: fuzz/corpus/<target>/ (small files written by hand; bench/fuzz adds a 3MF).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CURVY_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(fmt stl obj ply 3mf)
  add_executable(fuzz_${fmt} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_${fmt} PRIVATE CURVY_FUZZ_EXT=".${fmt}")
  target_link_libraries(fuzz_${fmt} PRIVATE curvy_io curvy_mesh curvy_flags)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_settings fuzz_settings.cpp)
target_link_libraries(fuzz_settings PRIVATE curvy_settings curvy_flags)
target_link_options(fuzz_settings PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_gcode fuzz_gcode.cpp)
target_link_libraries(fuzz_gcode PRIVATE curvy_analysis curvy_gcode curvy_flags)
target_link_options(fuzz_gcode PRIVATE -fsanitize=fuzzer)
