# The `knurl` command-line program: render, bench, compare, list, diff.
file(GLOB knurl_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(knurl ${knurl_app_sources})
target_link_libraries(knurl PRIVATE knurl_scenes knurl_reference CLI11::CLI11)
set_target_properties(knurl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
