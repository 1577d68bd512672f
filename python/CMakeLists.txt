# The Python module `bubbles` (pybind11 over bubbles::geometry, flow and io; docs/python.md).
# BUBBLES_PYTHON: AUTO builds it when pybind11 and Debian's python3 headers are found, ON
# requires them, OFF skips this folder (the top-level CMakeLists.txt).

# Debian's interpreter, not a pyenv one found first on PATH: only /usr/bin/python3 sees the
# python3-numpy / python3-pytest / python3-matplotlib / python3-meshio packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter of the Python module")
endif()
set(PYBIND11_FINDPYTHON ON)
if(BUBBLES_PYTHON STREQUAL "ON")
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
else()
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    message(STATUS "bubbles: Python module not built (pybind11-dev / python3-dev not found; "
                   "BUBBLES_PYTHON=ON makes this an error)")
    return()
  endif()
endif()
message(STATUS "bubbles: Python module built for ${Python_EXECUTABLE} (Python ${Python_VERSION}, "
               "pybind11 ${pybind11_VERSION}) into ${CMAKE_BINARY_DIR}/python/bubbles")

set(BUBBLES_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/bubbles)
pybind11_add_module(bubbles_python MODULE NO_EXTRAS
  src/module.cpp src/arrays.cpp src/errors.cpp src/bind_cell.cpp src/bind_surface.cpp src/bind_metrics.cpp
  src/bind_obstacle.cpp src/bind_field.cpp src/bind_simulation.cpp src/bind_recording.cpp
  src/bind_io.cpp)
target_link_libraries(bubbles_python PRIVATE bubbles::io bubbles::flow bubbles::geometry
                                             bubbles_warnings)
target_include_directories(bubbles_python PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(bubbles_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${BUBBLES_PYTHON_PACKAGE_DIR})

# The pure-Python part of the package is copied next to the extension, so that
# PYTHONPATH=build/python imports the package from the build tree.
set(BUBBLES_PYTHON_FILES __init__.py __init__.pyi _core.pyi py.typed)
foreach(f ${BUBBLES_PYTHON_FILES})
  configure_file(bubbles/${f} ${BUBBLES_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# `cmake --install` puts the package in the interpreter's site directory for the install prefix,
# given relative to the prefix so that `cmake --install --prefix X` moves it along. Debian's
# interpreter reads /usr/lib/python3/dist-packages (prefix /usr) and
# <prefix>/lib/python3.X/dist-packages (/usr/local); others read lib/python3.X/site-packages.
if(NOT DEFINED BUBBLES_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c [=[
import sys, sysconfig
prefix = sys.argv[1]
names = sysconfig.get_scheme_names()
if "deb_system" in names and prefix == "/usr":
    path = sysconfig.get_path("platlib", "deb_system", vars={"base": "/usr", "platbase": "/usr"})
else:
    path = sysconfig.get_path("platlib", "posix_prefix", vars={"base": prefix, "platbase": prefix})
    if "deb_system" in names:
        path = path.replace("site-packages", "dist-packages")
print(path[len(prefix):].lstrip("/"), end="")
]=] ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE site_dir RESULT_VARIABLE site_rc)
  if(NOT site_rc EQUAL 0 OR site_dir STREQUAL "")
    message(FATAL_ERROR "bubbles: could not ask ${Python_EXECUTABLE} for its site directory")
  endif()
  set(BUBBLES_PYTHON_INSTALL_DIR ${site_dir} CACHE STRING
      "Where `cmake --install` puts the package bubbles/, relative to CMAKE_INSTALL_PREFIX")
endif()
install(TARGETS bubbles_python LIBRARY DESTINATION ${BUBBLES_PYTHON_INSTALL_DIR}/bubbles COMPONENT python)
foreach(f ${BUBBLES_PYTHON_FILES})
  install(FILES bubbles/${f} DESTINATION ${BUBBLES_PYTHON_INSTALL_DIR}/bubbles COMPONENT python)
endforeach()

# The C++ reference the pytest suite compares the bindings with, bit for bit.
add_executable(bubbles_python_reference tests_support/reference.cpp)
target_link_libraries(bubbles_python_reference PRIVATE bubbles::io bubbles::flow
                                                       bubbles::geometry bubbles_warnings)
target_include_directories(bubbles_python_reference PRIVATE ${PROJECT_SOURCE_DIR})

if(BUBBLES_BUILD_TESTS)
  # This folder is added before the top level's enable_testing().
  enable_testing()
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
      "BUBBLES_PY_REFERENCE=$<TARGET_FILE:bubbles_python_reference>"
      "BUBBLES_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1"
      "BUBBLES_EXE=$<TARGET_FILE:bubbles>")
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 600)
  # The worked research example of docs/python.md writes its table and its figure.
  add_test(NAME python.example_fairing_sweep
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/fairing_sweep.py
            --out ${CMAKE_CURRENT_BINARY_DIR}/example-out
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.example_fairing_sweep PROPERTIES ENVIRONMENT "${python_env}"
                       TIMEOUT 900)
  add_test(NAME python.example_meshio
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/bubble_to_meshio.py
            --out ${CMAKE_CURRENT_BINARY_DIR}/example-out
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.example_meshio PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
endif()
