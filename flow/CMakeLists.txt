# bubbles::flow: steady vector fields, lock-step integrators and (later) the bubble life cycle.
file(GLOB BUBBLES_FLOW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(bubbles_flow ${BUBBLES_FLOW_SOURCES})
add_library(bubbles::flow ALIAS bubbles_flow)
target_link_libraries(bubbles_flow PUBLIC bubbles::geometry PRIVATE TBB::tbb bubbles_warnings)
