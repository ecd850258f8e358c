# GeographicLib::GeographicLib, the imported target of Debian's
# libgeographiclib-dev (which ships no CMake package of its own, only a Find
# module outside CMake's search path). plumb_core links it for the geomagnetic
# field's spherical-harmonic synthesis (src/core/geomagnetic.cpp); the
# installed plumbConfig.cmake includes this file too, so that a program
# linking the static libraries finds it the same way. Sets
# GeographicLib_FOUND.
if(NOT TARGET GeographicLib::GeographicLib)
  find_path(GeographicLib_INCLUDE_DIR GeographicLib/SphericalHarmonic.hpp)
  find_library(GeographicLib_LIBRARY GeographicLib)
  if(GeographicLib_INCLUDE_DIR AND GeographicLib_LIBRARY)
    add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
    set_target_properties(GeographicLib::GeographicLib PROPERTIES
      IMPORTED_LOCATION ${GeographicLib_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${GeographicLib_INCLUDE_DIR})
  endif()
endif()
if(TARGET GeographicLib::GeographicLib)
  set(GeographicLib_FOUND TRUE)
else()
  set(GeographicLib_FOUND FALSE)
endif()
