# The exact reference: the displaced height field ray-marched per pixel, and the image metrics that
# measure every rasterized technique against it.
file(GLOB knurl_reference_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(knurl_reference STATIC ${knurl_reference_sources})
target_include_directories(knurl_reference PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(knurl_reference PUBLIC knurl_scenes TBB::tbb)
