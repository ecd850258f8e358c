# The Python module plumb (docs/python.md): one extension module file,
# plumb.cpython-*.so, in this build folder (importable with
# PYTHONPATH=<build>/python), installed into the Python path of the install
# prefix. A thin layer over the library, as the plumb tool is. The interpreter,
# pybind11 and NumPy are found in the top CMakeLists.txt (the tests use them too).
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
