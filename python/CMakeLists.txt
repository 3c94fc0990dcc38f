# The Python module `setloc` (pybind11): the command's scene reader and JSON
# writer (setloc_cli) behind setloc.locate(), the planar batch solvers behind
# setloc.triangulate(). Installed into the Debian layout of site packages.
pybind11_add_module(setloc_python setloc_module.cpp)
set_target_properties(setloc_python PROPERTIES OUTPUT_NAME setloc)
target_link_libraries(setloc_python PRIVATE setloc_cli)
setloc_target_defaults(setloc_python)

set(SETLOC_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where the Python module is installed, relative to the prefix")
if(SETLOC_INSTALL)
  install(TARGETS setloc_python LIBRARY DESTINATION ${SETLOC_PYTHON_INSTALL_DIR})
endif()
