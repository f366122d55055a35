# Benchmarks: JSON out, a short table last (docs/performance.md). `benchmarks/run` builds and
# runs them and draws the figures.
add_executable(bench_pattern bench_pattern.cpp)
target_link_libraries(bench_pattern PRIVATE pattern CLI11::CLI11)
target_compile_definitions(bench_pattern PRIVATE PATTERN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes")
set_target_properties(bench_pattern PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The test fixtures that need only libpattern (tests/support/garment_fixtures.h, the solver
# tests' half-shell cylinder in tests/solve/solve_fixtures.h): the benchmarks include them
# rather than keep copies that could drift.
set(PATTERN_TEST_FIXTURES "${PROJECT_SOURCE_DIR}/tests")
target_include_directories(bench_pattern PRIVATE "${PATTERN_TEST_FIXTURES}")

# The default-mode solve on the half-shell cylinder with LSCM alongside: the quick instrument for
# solver speed work (prints one JSON line).
add_executable(relax_timing relax_timing.cpp)
target_link_libraries(relax_timing PRIVATE pattern CLI11::CLI11)
target_include_directories(relax_timing PRIVATE "${PATTERN_TEST_FIXTURES}")
set_target_properties(relax_timing PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# The solver's acceptance figures (issue 6, acceptance 2 and 4): the paper's cylinder result and
# the real meshes in both modes (`benchmarks/run --acceptance`).
add_executable(bench_acceptance bench_acceptance.cpp)
target_link_libraries(bench_acceptance PRIVATE pattern CLI11::CLI11)
target_include_directories(bench_acceptance PRIVATE "${PATTERN_TEST_FIXTURES}")
target_compile_definitions(bench_acceptance PRIVATE PATTERN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
                                                    PATTERN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_acceptance PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Default mode's robustness over a family of hard garments, sewn saddle pairs with one strain
# anchor (docs/performance.md, "Default mode on hard garments").
add_executable(bench_sewn_saddles bench_sewn_saddles.cpp)
target_link_libraries(bench_sewn_saddles PRIVATE pattern CLI11::CLI11)
target_include_directories(bench_sewn_saddles PRIVATE "${PATTERN_TEST_FIXTURES}")
set_target_properties(bench_sewn_saddles PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# What the fabric's friction on skin changes: a tapered sleeve and the graduated liner solved
# frictionless and with friction, judged at one reference friction (docs/performance.md).
add_executable(bench_friction bench_friction.cpp)
target_link_libraries(bench_friction PRIVATE pattern CLI11::CLI11)
target_include_directories(bench_friction PRIVATE "${PATTERN_TEST_FIXTURES}")
target_compile_definitions(bench_friction PRIVATE PATTERN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_friction PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
