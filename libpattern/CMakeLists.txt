# Sources are globbed so that each area can add files without touching this list;
# CONFIGURE_DEPENDS makes ninja notice new files.
file(GLOB_RECURSE PATTERN_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(pattern STATIC ${PATTERN_SOURCES})
target_include_directories(pattern PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                   PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_options(pattern PRIVATE -Wall -Wextra -Werror=switch -Wno-unused-parameter)
target_link_libraries(pattern
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL CGAL::Eigen3_support assimp::assimp SuiteSparse::CHOLMOD SuiteSparse::SPQR)
target_compile_definitions(pattern PRIVATE PATTERN_VERSION="${PROJECT_VERSION}")
