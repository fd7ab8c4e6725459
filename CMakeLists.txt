cmake_minimum_required(VERSION 3.16)
project(mjls VERSION 0.1.0 LANGUAGES CXX)

option(MJLS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MJLS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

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

include(GNUInstallDirs)

add_subdirectory(core)
add_subdirectory(hri)
add_subdirectory(identification)
add_subdirectory(tuning)
add_subdirectory(apps)

if(MJLS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MJLS_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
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
