find_package(GTest REQUIRED)
include(GoogleTest)

# tests/support: generated meshes and helpers shared by every test area.
file(GLOB PATTERN_TEST_SUPPORT CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(pattern_test_support STATIC ${PATTERN_TEST_SUPPORT})
target_include_directories(pattern_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pattern_test_support PUBLIC pattern GTest::gtest)
target_compile_definitions(pattern_test_support PUBLIC
  PATTERN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PATTERN_SHARED_MESHES="${PROJECT_SOURCE_DIR}/../shared/meshes"
  PATTERN_TOOL="$<TARGET_FILE:pattern_tool>")

# One test executable per area (tests/<area>/*_test.cpp), so areas build in parallel.
file(GLOB PATTERN_TEST_AREAS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(area_dir ${PATTERN_TEST_AREAS})
  get_filename_component(area "${area_dir}" NAME)
  if(NOT IS_DIRECTORY "${area_dir}" OR area STREQUAL "support")
    continue()
  endif()
  file(GLOB_RECURSE area_tests CONFIGURE_DEPENDS "${area_dir}/*_test.cpp")
  if(NOT area_tests)
    continue()
  endif()
  add_executable(${area}_tests ${area_tests})
  target_link_libraries(${area}_tests PRIVATE pattern_test_support GTest::gtest_main)
  add_dependencies(${area}_tests pattern_tool)
  gtest_discover_tests(${area}_tests
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS "${area}" TIMEOUT 300
    DISCOVERY_TIMEOUT 60)
endforeach()
