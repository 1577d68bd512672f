# bubbles::geometry: the bubble surface (paper section 2). CGAL is confined to the
# *_cgal.cpp files so that only they pay its compile time.
file(GLOB BUBBLES_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bubbles_geometry ${BUBBLES_GEOMETRY_SOURCES})
add_library(bubbles::geometry ALIAS bubbles_geometry)
target_include_directories(bubbles_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubbles_geometry
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE CGAL::CGAL OpenSubdiv::osdCPU OpenMeshTools bubbles_warnings)
target_compile_definitions(bubbles_geometry PUBLIC _USE_MATH_DEFINES)
