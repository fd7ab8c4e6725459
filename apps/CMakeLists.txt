find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# main.cc silences glog (Ceres' logger) once at start-up; the libraries never touch it.
find_package(glog REQUIRED CONFIG)
# Command implementations live in one static library so that tests can link them.
add_library(mjls_apps STATIC
  cli_support.cc
  output_files.cc
  stability_command.cc
  export_command.cc
  certify_command.cc
  personalize_command.cc
  design_command.cc
  identification_commands.cc
  simulate_command.cc
  tune_command.cc
  progress.cc
  analyze_command.cc
  reproduce_command.cc
  calibrate_command.cc
  bench_command.cc
  figure_output.cc
  processes.cc
)
target_include_directories(mjls_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mjls_apps PUBLIC mjls::report mjls::io mjls::hri mjls::identification mjls::tuning yaml-cpp
                      nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_options(mjls_apps PRIVATE -Wall -Wextra)

add_executable(mjls main.cc)
target_link_libraries(mjls PRIVATE mjls_apps glog::glog)
# MPI only in the executable (main.cc, mpi_session.cc): the libraries and
# mjls_apps see core::Communicator, never an MPI header.
if(MJLS_MPI_ENABLED)
  target_sources(mjls PRIVATE mpi_session.cc)
  target_link_libraries(mjls PRIVATE MPI::MPI_CXX)
  target_compile_definitions(mjls PRIVATE MJLS_WITH_MPI)
endif()
install(TARGETS mjls RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
