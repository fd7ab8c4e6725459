cmake_minimum_required(VERSION 3.16)
project(mjls VERSION 0.1.0 LANGUAGES CXX)

option(MJLS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MJLS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MJLS_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; the fuzz preset)" OFF)
# MPI for `mpirun -np N mjls analyze|tune` (docs/MPI.md). AUTO: with MPI when
# find_package(MPI) finds it (so the release preset CI builds includes it and
# runs the 2-rank test), without otherwise; ON: MPI required; OFF: never.
set(MJLS_WITH_MPI AUTO CACHE STRING "Build the MPI support of mjls analyze/tune: AUTO, ON or OFF")
set_property(CACHE MJLS_WITH_MPI PROPERTY STRINGS AUTO ON OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(MJLS_CCACHE ccache)
if(MJLS_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MJLS_CCACHE})
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED CONFIG)
set(MJLS_MPI_ENABLED OFF)
if(NOT MJLS_WITH_MPI STREQUAL "AUTO" AND NOT MJLS_WITH_MPI)
  message(STATUS "mjls: MPI off (MJLS_WITH_MPI=${MJLS_WITH_MPI})")
else()
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only; no MPI C++ bindings
  if(MJLS_WITH_MPI STREQUAL "AUTO")
    find_package(MPI COMPONENTS CXX QUIET)
  else()
    find_package(MPI COMPONENTS CXX REQUIRED)
  endif()
  set(MJLS_MPI_ENABLED ${MPI_CXX_FOUND})
  message(STATUS "mjls: MPI ${MJLS_MPI_ENABLED} (MJLS_WITH_MPI=${MJLS_WITH_MPI}; mpiexec: ${MPIEXEC_EXECUTABLE})")
endif()

include(GNUInstallDirs)

# The Python module `mjls` (python/, pybind11). AUTO: built when pybind11 and
# Python 3's development files are found; ON: both required; OFF: never.
set(MJLS_PYTHON AUTO CACHE STRING "Build the Python module mjls (python/): AUTO, ON or OFF")
set_property(CACHE MJLS_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(MJLS_PYTHON_ENABLED OFF)
if(NOT MJLS_PYTHON STREQUAL "AUTO" AND NOT MJLS_PYTHON)
  message(STATUS "mjls: Python module off (MJLS_PYTHON=${MJLS_PYTHON})")
else()
  # Debian's interpreter, not one that comes first on PATH (pyenv, conda):
  # the module is built for one interpreter and installed into its dist-packages.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  if(MJLS_PYTHON STREQUAL "AUTO")
    find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
    if(Python3_FOUND)
      find_package(pybind11 CONFIG QUIET)
    endif()
  else()
    find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(MJLS_PYTHON_ENABLED ON)
  endif()
  if(MJLS_PYTHON_ENABLED)
    message(STATUS "mjls: Python module ON (MJLS_PYTHON=${MJLS_PYTHON}; Python3 ${Python3_VERSION} "
                   "${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
  else()
    message(STATUS "mjls: Python module OFF (MJLS_PYTHON=AUTO; Python 3 development files or pybind11 not found: "
                   "apt-get install python3-dev pybind11-dev, or run scripts/setup.sh)")
  endif()
endif()

add_subdirectory(core)
add_subdirectory(hri)
add_subdirectory(identification)
add_subdirectory(tuning)
add_subdirectory(io)
add_subdirectory(report)
add_subdirectory(apps)
if(MJLS_PYTHON_ENABLED)
  # The extension module links the static libraries into a shared object.
  set_target_properties(mjls_core mjls_io mjls_hri mjls_identification mjls_tuning mjls_report mjls_apps
                        PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

if(MJLS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MJLS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(MJLS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# find_package(mjls CONFIG) for downstream projects: mjls::core, mjls::hri,
# mjls::identification (and mjls::tuning), each with its dependencies.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/mjlsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mjlsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mjls)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mjlsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mjlsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mjlsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mjls)
install(EXPORT mjlsTargets NAMESPACE mjls:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mjls)
