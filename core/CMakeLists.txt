add_library(mjls_core
  src/markov_chain.cc
  src/matrix_checks.cc
  src/jump_linear_system.cc
  src/discretization.cc
  src/distribution.cc
  src/types.cc
  src/format.cc
  src/resource_bounds.cc
  src/statistics.cc
  src/parallel_for.cc
  src/riccati.cc
  src/design.cc
  src/newton_kleinman.cc
  src/robust_regulator.cc
  src/stability.cc
  src/batch_stability.cc
  src/mode_detection.cc
)
add_library(mjls::core ALIAS mjls_core)
set_target_properties(mjls_core PROPERTIES EXPORT_NAME core)
target_compile_features(mjls_core PUBLIC cxx_std_17)
target_include_directories(mjls_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mjls_core PUBLIC Eigen3::Eigen Threads::Threads)
# The batched-verdict kernels (templates: StabilityKernel, RowFamilyKernel, the Jury test,
# SpectralRadiusSolver) are mjls's own, not its API: core/internal is never installed
# (Ceres' internal/ceres). mjls_core_internal hands them to hri, the tests and the benchmarks.
target_include_directories(mjls_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
add_library(mjls_core_internal INTERFACE)
target_include_directories(mjls_core_internal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(mjls_core_internal INTERFACE mjls_core)
target_compile_options(mjls_core PRIVATE -Wall -Wextra)

install(TARGETS mjls_core EXPORT mjlsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
