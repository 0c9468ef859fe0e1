# The `isokit` Python module (pybind11, Debian's pybind11-dev) for Debian's /usr/bin/python3.
# Built into this folder of the build tree (PYTHONPATH=<build>/python imports it); `cmake --install`
# puts it into the Python path of the install prefix. Its pytest suite runs from ctest.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Not a pyenv or virtualenv interpreter that happens to be first on PATH: the module must match
  # the interpreter whose numpy, pytest and scikit-image the tests use.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The static libraries go into a shared object.
set_target_properties(isokit_samples PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(isokit_python MODULE isokit_module.cpp)
set_target_properties(isokit_python PROPERTIES OUTPUT_NAME isokit
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(isokit_python PRIVATE isokit::extract isokit::samples)

# Debian's interpreter reads <prefix>/lib/python3.X/dist-packages for prefixes other than /usr.
set(ISOKIT_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where `cmake --install` puts the isokit Python module (relative to the prefix)")
install(TARGETS isokit_python LIBRARY DESTINATION ${ISOKIT_PYTHON_INSTALL_DIR})

if(ISOKIT_BUILD_TESTS)
  # A non-zero exit fails the test; that includes pytest's 5 (no tests collected).
  add_test(NAME "python: pytest" COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties("python: pytest" PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};ISOKIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
