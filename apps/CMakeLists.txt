file(GLOB BUBBLES_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bubbles ${BUBBLES_APP_SOURCES})
target_link_libraries(bubbles PRIVATE bubbles::viewer bubbles::io bubbles::geometry bubbles_warnings Threads::Threads)
target_compile_definitions(bubbles PRIVATE BUBBLES_VERSION="${PROJECT_VERSION}")
