# Benchmarks: JSON out, a short table last (docs/performance.md). `benchmarks/run` builds and
# runs them and draws the figures.
add_executable(bench_pattern bench_pattern.cpp)
target_link_libraries(bench_pattern PRIVATE pattern)
target_compile_definitions(bench_pattern PRIVATE PATTERN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
set_target_properties(bench_pattern PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The default-mode solve on the half-shell cylinder with LSCM alongside: the quick instrument for
# solver speed work (prints one JSON line).
add_executable(relax_timing relax_timing.cpp)
target_link_libraries(relax_timing PRIVATE pattern)
set_target_properties(relax_timing PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
