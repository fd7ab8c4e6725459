# mjls::hri: the paper's human–robot application on top of the generic core:
# the SRPAR + human plant (eqs. 20–22), the impedance loop (15–18), the derived
# uncertainty, the scenario model, the design pipeline, the robustness study and
# the interaction test, and the diagnoses of designs and studies. Eigen only;
# no file formats.
add_library(mjls_hri
  src/srpar.cc
  src/human_distribution.cc
  src/certificate.cc
  src/uncertainty_bound.cc
  src/robustness.cc
  src/robustness_options.cc
  src/robustness_histogram.cc
  src/interaction.cc
  src/scenario.cc
  src/design.cc
  src/study.cc
  src/published.cc
  src/performance.cc
  src/diagnosis.cc
  src/mu_study.cc
)
add_library(mjls::hri ALIAS mjls_hri)
set_target_properties(mjls_hri PROPERTIES EXPORT_NAME hri)
target_compile_features(mjls_hri PUBLIC cxx_std_17)
target_include_directories(mjls_hri PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mjls_hri PUBLIC mjls::core PRIVATE $<BUILD_INTERFACE:mjls_core_internal>)
target_compile_options(mjls_hri PRIVATE -Wall -Wextra)

install(TARGETS mjls_hri EXPORT mjlsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
