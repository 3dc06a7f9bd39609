# Saliency and orientation timings on the shared models (plain timer).
add_executable(bench_orient_saliency bench_orient_saliency.cpp)
target_link_libraries(bench_orient_saliency PRIVATE curvy_orient curvy_saliency curvy_io curvy_flags)
target_compile_definitions(bench_orient_saliency PRIVATE CURVY_BENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
# Saliency on dense icospheres (1M, 1.3M, 2M faces): the proxy's bounded work per vertex.
add_executable(bench_saliency_dense bench_saliency_dense.cpp)
target_link_libraries(bench_saliency_dense PRIVATE curvy_saliency curvy_flags)
# Saliency on one model file (optionally refined to N faces): bounded vs before vs exact, with Spearman's rho.
add_executable(bench_saliency_model bench_saliency_model.cpp)
target_link_libraries(bench_saliency_model PRIVATE curvy_saliency curvy_io curvy_mesh curvy_flags)
