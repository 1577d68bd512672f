# bubbles::geometry: the bubble surface (paper section 2).
#
# CGAL is confined to the *_cgal.cpp files. They are compiled as their own object library so that
# CGAL's compile options (notably -frounding-math, which its interval arithmetic needs) apply to
# them only and not to the fairing hot path (measured 5-8% slower with it).
# The fairing hot path is surface.cpp (schedule) and fairing_pass.cpp (one pass); its header
# fairing_pass.h is internal to this library and not installed (cmake/install.cmake).
file(GLOB BUBBLES_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB BUBBLES_GEOMETRY_CGAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cgal.cpp)
list(REMOVE_ITEM BUBBLES_GEOMETRY_SOURCES ${BUBBLES_GEOMETRY_CGAL_SOURCES})

add_library(bubbles_geometry_cgal OBJECT ${BUBBLES_GEOMETRY_CGAL_SOURCES})
target_include_directories(bubbles_geometry_cgal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bubbles_geometry_cgal PRIVATE CGAL::CGAL Eigen3::Eigen OpenMeshCore
                      bubbles_warnings)
set_target_properties(bubbles_geometry_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(bubbles_geometry ${BUBBLES_GEOMETRY_SOURCES} $<TARGET_OBJECTS:bubbles_geometry_cgal>)
add_library(bubbles::geometry ALIAS bubbles_geometry)
target_include_directories(bubbles_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/bubbles>)
target_link_libraries(bubbles_geometry
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE $<LINK_ONLY:CGAL::CGAL> OpenSubdiv::osdCPU OpenMeshTools bubbles_warnings)
target_compile_definitions(bubbles_geometry PUBLIC _USE_MATH_DEFINES)
