paraview_add_plugin(BubblesPlugin
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES Bubbles::StreamBubbles
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML StreamBubbles.xml)
