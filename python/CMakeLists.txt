# Python bindings: the extension module `carbody` (pybind11 from Debian: pybind11-dev,
# python3-pybind11), built into build/python/ so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import carbody"
# works after tools/build.sh. `cmake --install` puts it where Debian's python3 looks
# (<prefix>/lib/python3.X/dist-packages: /usr/local/lib/python3.11/dist-packages by default).
# Debian's interpreter, not another python3 first on the PATH (pyenv): the module is built for it.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "pybind11's name for it")
# Its headers as it reports them (FindPython otherwise can take another installation's include
# directory, e.g. pyenv's, whose Python.h does not match the interpreter).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_paths()['include'])"
                OUTPUT_VARIABLE CARBODY_PYTHON_INCLUDE OUTPUT_STRIP_TRAILING_WHITESPACE
                COMMAND_ERROR_IS_FATAL ANY)
set(Python3_INCLUDE_DIR ${CARBODY_PYTHON_INCLUDE})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

# NO_EXTRAS: no link-time optimisation (the carbody libraries are not LTO objects; it only
# lengthens the link)
pybind11_add_module(carbody_python NO_EXTRAS carbody_module.cpp)
set_target_properties(carbody_python PROPERTIES
  OUTPUT_NAME carbody
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(carbody_python PRIVATE carbody_pipeline carbody_build_info carbody_warnings)

set(CARBODY_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the Python module (relative to the prefix)")
install(TARGETS carbody_python LIBRARY DESTINATION ${CARBODY_PYTHON_INSTALL_DIR})

if(CARBODY_BUILD_TESTS)
  # One ctest entry per test method (python_test_...), so that they run in parallel and each stays
  # short; the names are read from the file, which re-runs the configuration when it changes.
  set(CARBODY_PYTHON_TEST_FILE ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_carbody.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CARBODY_PYTHON_TEST_FILE})
  file(STRINGS ${CARBODY_PYTHON_TEST_FILE} CARBODY_PYTHON_TEST_LINES REGEX "^    def test_[a-z0-9_]+\\(")
  foreach(line IN LISTS CARBODY_PYTHON_TEST_LINES)
    string(REGEX REPLACE "^    def (test_[a-z0-9_]+)\\(.*" "\\1" name "${line}")
    add_test(NAME python_${name}
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                     ${Python3_EXECUTABLE} ${CARBODY_PYTHON_TEST_FILE}
                     --carbody $<TARGET_FILE:carbody> Bindings.${name})
    set_tests_properties(python_${name} PROPERTIES LABELS regression)
  endforeach()
endif()
