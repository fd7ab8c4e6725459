find_package(Ceres REQUIRED CONFIG)

add_library(mjls_identification
  src/log.cc
  src/identify.cc
  src/segment_data.cc
  src/spike_repair.cc
  src/equation_error.cc
  src/output_error.cc
  src/noise_estimation.cc
  src/filtered_noise_covariance.cc
  src/hac_covariance.cc
  src/segment_qr.cc
  src/diagnostics.cc
  src/synthetic.cc
  src/calibration.cc
  src/scenario_calibration.cc
  src/hmm.cc
  src/switching_em.cc
  src/switching.cc
  src/switching_bootstrap.cc
  src/transition_estimate.cc
  src/session.cc
)
add_library(mjls::identification ALIAS mjls_identification)
set_target_properties(mjls_identification PROPERTIES EXPORT_NAME identification)
target_compile_features(mjls_identification PUBLIC cxx_std_17)
target_include_directories(mjls_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Ceres stays private: no Ceres type appears in the public headers.
target_link_libraries(mjls_identification PUBLIC mjls::hri Eigen3::Eigen PRIVATE Ceres::ceres)
target_compile_options(mjls_identification PRIVATE -Wall -Wextra)

install(TARGETS mjls_identification EXPORT mjlsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

