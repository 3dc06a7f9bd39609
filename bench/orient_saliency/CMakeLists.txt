# Saliency and orientation timings on the shared models (plain timer).
add_executable(bench_orient_saliency bench_orient_saliency.cpp)
target_link_libraries(bench_orient_saliency PRIVATE curvy_orient curvy_saliency curvy_io curvy_flags)
target_compile_definitions(bench_orient_saliency PRIVATE CURVY_BENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
