# The Python module plumb (docs/python.md): one extension module file,
# plumb.cpython-*.so, in this build folder (importable with
# PYTHONPATH=<build>/python), installed into the Python path of the install
# prefix. A thin layer over the library, as the plumb tool is.
#
# The interpreter is Debian's, /usr/bin/python3, whose packages provide
# pybind11, NumPy and pytest (python3-dev, pybind11-dev, python3-numpy,
# python3-pytest), unless Python_EXECUTABLE names another.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python interpreter the module is built for")
endif()
plumb_find_package(Python python3-dev PLUMB_BUILD_PYTHON 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
plumb_find_package(pybind11 pybind11-dev PLUMB_BUILD_PYTHON 2.10 CONFIG)
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE plumb_numpy_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT plumb_numpy_rc EQUAL 0)
  message(FATAL_ERROR "PLUMB_BUILD_PYTHON needs NumPy for ${Python_EXECUTABLE}, which was not found: install Debian's "
                      "python3-numpy (scripts/setup.sh --tests installs it)")
endif()

pybind11_add_module(plumb_python MODULE plumb_module.cpp)
set_target_properties(plumb_python PROPERTIES OUTPUT_NAME plumb LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(plumb_python PRIVATE plumb::plumb plumb_private_headers fmt::fmt)
target_compile_options(plumb_python PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>)
set(PLUMB_PYTHON_MODULE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "the folder of the built module")

# Where `cmake --install` puts it: the interpreter's platlib for the install
# prefix, relative to the prefix (sysconfig): with the prefix /usr, Debian's
# deb_system scheme (lib/python3/dist-packages); otherwise the interpreter's
# default scheme (Debian: lib/python3.X/dist-packages, which /usr/local holds).
execute_process(COMMAND ${Python_EXECUTABLE} -c [=[
import os, sys, sysconfig
prefix = sys.argv[1]
scheme = "deb_system" if prefix == "/usr" and "deb_system" in sysconfig.get_scheme_names() \
    else sysconfig.get_default_scheme()
paths = sysconfig.get_paths(scheme, vars={"base": prefix, "platbase": prefix})
print(os.path.relpath(paths["platlib"], paths["data"]), end="")
]=] ${CMAKE_INSTALL_PREFIX} RESULT_VARIABLE plumb_site_rc OUTPUT_VARIABLE plumb_python_site ERROR_VARIABLE plumb_site_err)
if(NOT plumb_site_rc EQUAL 0)
  message(FATAL_ERROR "PLUMB_BUILD_PYTHON: cannot tell ${Python_EXECUTABLE}'s module folder: ${plumb_site_err}")
endif()
set(PLUMB_PYTHON_INSTALL_DIR ${plumb_python_site} CACHE PATH
    "where cmake --install puts the Python module, relative to the install prefix")
if(PLUMB_INSTALL)
  install(TARGETS plumb_python LIBRARY DESTINATION ${PLUMB_PYTHON_INSTALL_DIR})
endif()
