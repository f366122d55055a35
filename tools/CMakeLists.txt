add_executable(pattern_tool pattern.cpp)
set_target_properties(pattern_tool PROPERTIES OUTPUT_NAME pattern RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
target_compile_options(pattern_tool PRIVATE -Wall -Wextra -Werror=switch)
target_link_libraries(pattern_tool PRIVATE pattern CLI11::CLI11)
