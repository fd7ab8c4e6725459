# mjls::io: the file formats of mjls (YAML problem and scenario files, JSON
# results), one decoder and one encoder per library type, so that the
# command-line tool and the Python module read and write the same bytes. The
# libraries below it (core, hri, identification, tuning) know no file format.
# Not installed yet: its users are the CLI and the Python module.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(mjls_io STATIC
  src/yaml_fields.cc
  src/json.cc
  src/problem_file.cc
)
add_library(mjls::io ALIAS mjls_io)
target_compile_features(mjls_io PUBLIC cxx_std_17)
target_include_directories(mjls_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mjls_io PUBLIC mjls::core yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(mjls_io PRIVATE -Wall -Wextra)
