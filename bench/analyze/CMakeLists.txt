# `curvy analyze` on one dense layer: time against the segment count.
add_executable(bench_analyze_dense bench_analyze_dense.cpp)
target_link_libraries(bench_analyze_dense PRIVATE curvy_analysis curvy_flags)
