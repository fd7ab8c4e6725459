# mjls::io: the file formats of mjls (YAML problem, scenario and gains files,
# the published numbers, CSV and MAT logs, JSON and MAT results), one decoder
# and one encoder per library type, so that the command-line tool and the
# Python module read and write the same bytes. The libraries below it (core,
# hri, identification, tuning) know no file format.
# Not installed yet: its users are the CLI and the Python module.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# MATLAB .mat logs in and results out (io/src/mat_file.cc): libmatio, a Debian
# package like the others (libmatio-dev, with HDF5 for v7.3 files), required.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO IMPORTED_TARGET matio)
if(NOT MATIO_FOUND)
  message(FATAL_ERROR "matio not found (MAT files): install libmatio-dev, e.g. with scripts/setup.sh")
endif()
# mjls loads it at run time, on the first MAT file (io/src/matio_library.cc): by
# its SONAME, read here from the library it would have linked.
find_library(MJLS_MATIO_LIBRARY NAMES matio HINTS ${MATIO_LIBRARY_DIRS} REQUIRED)
execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${MJLS_MATIO_LIBRARY} OUTPUT_VARIABLE _matio_headers ERROR_QUIET)
string(REGEX MATCH "SONAME +([^ \n]+)" _matio_soname "${_matio_headers}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "cannot read the SONAME of ${MJLS_MATIO_LIBRARY} (objdump -p)")
endif()
set(MJLS_MATIO_SONAME ${CMAKE_MATCH_1} CACHE INTERNAL "the SONAME of matio (io/src/matio_library.cc, fuzz/)")
message(STATUS "matio ${MATIO_VERSION} (${MJLS_MATIO_SONAME}, loaded at first use): .mat logs (v5, v7.3) and --mat outputs")


add_library(mjls_io STATIC
  src/yaml_fields.cc
  src/json.cc
  src/problem_file.cc
  src/scenario_file.cc
  src/gains_file.cc
  src/paper_results_file.cc
  src/mat_file.cc
  src/identification_files.cc
  src/study_json.cc
  src/option_text.cc
  src/tune_history.cc
  src/file_identity.cc
  src/tuning_json.cc
  src/bench_suite.cc
  src/table_formats.cc
  src/matio_library.cc
  src/mat_variables.cc
  src/child_process.cc
  src/scenario_problem.cc
  src/calibration_json.cc
  src/personalize.cc
)
add_library(mjls::io ALIAS mjls_io)
# The default scenario, the published numbers and the tuned designs, built in
# (DefaultScenarioText, PaperResultsText, TunedScenarioText).
include(${CMAKE_CURRENT_SOURCE_DIR}/embedded_resources.cmake)
target_compile_features(mjls_io PUBLIC cxx_std_17)
target_include_directories(mjls_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# zlib: the Adler-32 check of a MAT file's compressed variables (matio stops inflating early).
find_package(ZLIB REQUIRED)
target_link_libraries(mjls_io PUBLIC mjls::hri mjls::identification mjls::tuning yaml-cpp nlohmann_json::nlohmann_json
                      PRIVATE ${CMAKE_DL_LIBS} ZLIB::ZLIB)
# matio's and HDF5's headers only: the library is loaded at run time (src/matio_library.h).
target_include_directories(mjls_io PRIVATE ${MATIO_INCLUDE_DIRS})
set_source_files_properties(src/matio_library.cc PROPERTIES COMPILE_DEFINITIONS "MJLS_MATIO_SONAME=\"${MJLS_MATIO_SONAME}\"")
target_compile_options(mjls_io PRIVATE -Wall -Wextra)
