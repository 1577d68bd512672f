# The filter (client-server wrapped, so its header holds VTK types only) and the C++ layer between
# VTK and the bubbles library (plain sources, not wrapped).
vtk_module_add_module(Bubbles::StreamBubbles
  CLASSES vtkStreamBubbles
  SOURCES vtk_vector_field.cxx vtk_grid_walls.cxx vtk_inputs.cxx bubble_run.cxx vtk_outputs.cxx
          vtk_poly_data.cxx
  PRIVATE_HEADERS vtk_vector_field.h vtk_grid_walls.h vtk_inputs.h bubble_run.h vtk_outputs.h
                  vtk_poly_data.h)
vtk_module_link(Bubbles::StreamBubbles PRIVATE bubbles::io bubbles::flow bubbles::geometry TBB::tbb
                bubbles_warnings)
