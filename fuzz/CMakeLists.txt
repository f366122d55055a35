# Fuzz targets (PATTERN_BUILD_FUZZERS=ON): fuzz_scene (scene JSON parser and planner),
# fuzz_import (mesh import from memory, then validation), fuzz_run (the whole run on tiny random
# meshes and scenes). With clang they are libFuzzer binaries and the library is instrumented for
# coverage; with GCC they get a small standalone driver (fuzz/standalone_main.cpp) that replays a
# corpus and mutates it at random for a bounded time, so the sanitizer build can fuzz too.
# The seed corpus is made at run time by fuzz/make_corpus (never copied into the repository).
set(PATTERN_FUZZ_TARGETS fuzz_scene fuzz_import fuzz_run)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(pattern PRIVATE -fsanitize=fuzzer-no-link)
  set(pattern_fuzz_driver "")
  set(pattern_fuzz_link -fsanitize=fuzzer)
else()
  set(pattern_fuzz_driver "${CMAKE_CURRENT_LIST_DIR}/standalone_main.cpp")
  set(pattern_fuzz_link "")
endif()
foreach(target ${PATTERN_FUZZ_TARGETS})
  add_executable(${target} "${CMAKE_CURRENT_LIST_DIR}/${target}.cpp" ${pattern_fuzz_driver})
  target_link_libraries(${target} PRIVATE pattern)
  target_link_options(${target} PRIVATE ${pattern_fuzz_link})
  target_compile_definitions(${target} PRIVATE PATTERN_FUZZ_SCENE_DIR="${PROJECT_SOURCE_DIR}/meshes/scenes")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
endforeach()
add_custom_target(fuzzers DEPENDS ${PATTERN_FUZZ_TARGETS})
