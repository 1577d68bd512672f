find_package(GTest REQUIRED)
include(GoogleTest)
# One test program per source folder, mirroring the sources.
foreach(folder geometry flow io apps)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(_srcs)
    add_executable(test_${folder} ${_srcs})
    target_link_libraries(test_${folder} PRIVATE bubbles::io bubbles::flow bubbles::geometry GTest::gtest_main
                          bubbles_warnings)
    target_compile_definitions(test_${folder} PRIVATE
      BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      BUBBLES_EXE="$<TARGET_FILE:bubbles>")
    add_dependencies(test_${folder} bubbles)
    if(folder STREQUAL "geometry")
      # These tests compare with CGAL's own calls, which need CGAL's compile options.
      target_link_libraries(test_${folder} PRIVATE CGAL::CGAL)
    endif()
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
