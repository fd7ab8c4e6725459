# The Python package `mjls`: python/mjls/*.py and the extension mjls._mjls,
# assembled in <build>/python/mjls so that PYTHONPATH=<build>/python imports it.
# It links the libraries and mjls::io only, not the CLI (apps/). glog: the module
# silences it as main.cc does (Ceres logs through it).
find_package(glog REQUIRED CONFIG)
pybind11_add_module(mjls_python MODULE module.cc arguments.cc core_functions.cc scenario_functions.cc convert.cc
                    argument_checks.cc interrupt.cc)
set_target_properties(mjls_python PROPERTIES OUTPUT_NAME _mjls LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mjls)
target_link_libraries(mjls_python PRIVATE mjls::io glog::glog)
target_compile_options(mjls_python PRIVATE -Wall -Wextra)

set(MJLS_PYTHON_SOURCES mjls/__init__.py)
foreach(file ${MJLS_PYTHON_SOURCES})
  configure_file(${file} ${CMAKE_CURRENT_BINARY_DIR}/${file} COPYONLY)
endforeach()

# Where Debian's python3 looks for packages of the prefix: /usr ->
# lib/python3/dist-packages, /usr/local (and any other prefix, on PYTHONPATH)
# -> lib/python3.X/dist-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(MJLS_PYTHON_DEFAULT_DIR lib/python3/dist-packages)
else()
  set(MJLS_PYTHON_DEFAULT_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(MJLS_PYTHON_INSTALL_DIR ${MJLS_PYTHON_DEFAULT_DIR} CACHE STRING
    "Where cmake --install puts the package mjls (relative to the prefix, or absolute)")
install(TARGETS mjls_python LIBRARY DESTINATION ${MJLS_PYTHON_INSTALL_DIR}/mjls)
install(FILES ${MJLS_PYTHON_SOURCES} DESTINATION ${MJLS_PYTHON_INSTALL_DIR}/mjls)

# The module binds the libraries, never the CLI: refuse a build that links apps/.
get_target_property(_mjls_python_links mjls_python LINK_LIBRARIES)
if("mjls_apps" IN_LIST _mjls_python_links OR "mjls::apps" IN_LIST _mjls_python_links)
  message(FATAL_ERROR "python/: the module links mjls_apps; it must link the libraries and mjls::io only")
endif()
