find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# main.cc silences glog (Ceres' logger) once at start-up; the libraries never touch it.
find_package(glog REQUIRED CONFIG)
# MATLAB .mat logs in and results out (apps/mat_file.cc): libmatio, a Debian
# package like the others (libmatio-dev, with HDF5 for v7.3 files), required.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO IMPORTED_TARGET matio)
if(NOT MATIO_FOUND)
  message(FATAL_ERROR "matio not found (MAT files): install libmatio-dev, e.g. with scripts/setup.sh")
endif()
# mjls loads it at run time, on the first MAT file (apps/matio_library.cc): by
# its SONAME, read here from the library it would have linked.
find_library(MJLS_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${MJLS_MATIO_LIBRARY} OUTPUT_VARIABLE _matio_headers ERROR_QUIET)
string(REGEX MATCH "SONAME +([^ \n]+)" _matio_soname "${_matio_headers}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "cannot read the SONAME of ${MJLS_MATIO_LIBRARY} (objdump -p)")
endif()
set(MJLS_MATIO_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "the SONAME of matio (apps/matio_library.cc, fuzz/)")
message(STATUS "matio ${MATIO_VERSION} (${MJLS_MATIO_SONAME}, loaded at first use): .mat logs (v5, v7.3) and --mat outputs")

# Command implementations live in one static library so that tests can link them.
add_library(mjls_apps STATIC
  cli_support.cc
  output_files.cc
  gains_file.cc
  stability_command.cc
  export_command.cc
  design_command.cc
  identification_commands.cc
  identify_switching.cc
  simulate_command.cc
  scenario_file.cc
  paper_results_file.cc
  tune_history.cc
  tuned_designs.cc
  tune_command.cc
  figure_style.cc
  figures.cc
  progress.cc
  report.cc
  report_reproduce.cc
  report_scoreboard.cc
  analyze_command.cc
  reproduce_command.cc
  calibrate_command.cc
  processes.cc
  mat_file.cc
  matio_library.cc
)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario_embed.cmake)
target_include_directories(mjls_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# zlib: the Adler-32 check of a MAT file's compressed variables (matio stops inflating early).
find_package(ZLIB REQUIRED)
target_link_libraries(mjls_apps PUBLIC mjls::io mjls::hri mjls::identification mjls::tuning yaml-cpp
                      nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB)
# matio's and HDF5's headers only: the library is loaded at run time (matio_library.h).
target_include_directories(mjls_apps PRIVATE ${MATIO_INCLUDE_DIRS})
set_source_files_properties(matio_library.cc PROPERTIES COMPILE_DEFINITIONS "MJLS_MATIO_SONAME=\"${MJLS_MATIO_SONAME}\"")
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
