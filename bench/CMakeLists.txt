# Benchmarks: bench/run-peers (a script) times whole CLI runs side by side with
# PrusaSlicer and CuraEngine; the programs below time our stages. None of them
# runs in ctest: speed is measured here, not in tests.
add_executable(bench_stages bench_stages.cpp)
target_link_libraries(bench_stages PRIVATE curvy_pipeline curvy_flags)
target_compile_definitions(bench_stages PRIVATE CURVY_SHARED_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
# Saliency and build-orientation timings on the bunny, armadillo and umbrella.
add_subdirectory(orient_saliency)
# Regenerating after a paint stroke: a pipeline session on the bunny (issue 8).
add_executable(bench_session bench_session.cpp)
target_link_libraries(bench_session PRIVATE curvy_pipeline curvy_analysis curvy_flags)
target_compile_definitions(bench_session PRIVATE CURVY_SHARED_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
add_subdirectory(analyze)
# Refinement under the brush on a coarse CAD model (issue 8 "Painting").
add_executable(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE curvy_quality curvy_io curvy_flags)
target_compile_definitions(bench_refine PRIVATE CURVY_SHARED_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")

add_executable(bench_brush bench_brush.cpp)
target_link_libraries(bench_brush PRIVATE curvy_quality curvy_io curvy_flags)
target_compile_definitions(bench_brush PRIVATE CURVY_SHARED_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
# Build orientation on every shared model: eq. 1-2 alone vs the stable-pose print objective (README table).
add_executable(bench_orient_poses orient_poses/bench_orient_poses.cpp)
target_link_libraries(bench_orient_poses PRIVATE curvy_orient curvy_saliency curvy_io curvy_flags)
target_compile_definitions(bench_orient_poses PRIVATE CURVY_BENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/../shared/models")
# Bigger models made from the shared ones by longest-edge bisection (bench/scale, saliency).
add_executable(bench_remesh tools/bench_remesh.cpp)
target_link_libraries(bench_remesh PRIVATE curvy_mesh curvy_io curvy_flags)
