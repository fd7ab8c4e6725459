# libFuzzer targets (clang only; the `fuzz` preset): the parsers of user files.
# Each links only what its parser needs, so the preset builds in minutes.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MJLS_BUILD_FUZZERS needs clang (cmake --preset fuzz)")
endif()
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(MJLS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
# mjls::io's readers, compiled with the fuzzing flags into each target that reads YAML.
set(MJLS_FUZZ_IO_SOURCES ${PROJECT_SOURCE_DIR}/io/src/yaml_fields.cc ${PROJECT_SOURCE_DIR}/io/src/json.cc
    ${PROJECT_SOURCE_DIR}/apps/cli_support.cc)

# CSV experiment logs (identification::ParseLogCsv).
add_executable(fuzz_log_csv log_csv_fuzz.cc ${PROJECT_SOURCE_DIR}/identification/src/log.cc)
target_include_directories(fuzz_log_csv PRIVATE ${PROJECT_SOURCE_DIR}/identification/include)

# YAML loading with its caps and the design problem file (io/src/problem_file.cc).
add_executable(fuzz_problem_file problem_file_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/problem_file.cc
               ${MJLS_FUZZ_IO_SOURCES})
target_include_directories(fuzz_problem_file PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_problem_file PRIVATE mjls_core yaml-cpp nlohmann_json::nlohmann_json)

# Scenario files (io/src/scenario_file.cc: ParseScenario with hri's validation,
# ParseRobot, EmitScenario's round trip).
add_executable(fuzz_scenario_file scenario_file_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/scenario_file.cc
               ${MJLS_FUZZ_IO_SOURCES}
               ${PROJECT_BINARY_DIR}/io/generated/embedded_resources.cc)  # io/embedded_resources.cmake
target_include_directories(fuzz_scenario_file PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_scenario_file PRIVATE mjls_hri yaml-cpp nlohmann_json::nlohmann_json)

# Bench suites (io/src/bench_suite.cc: ParseBenchSuite, which loads the scenarios it names).
add_executable(fuzz_bench_suite bench_suite_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/bench_suite.cc
               ${PROJECT_SOURCE_DIR}/io/src/scenario_file.cc ${MJLS_FUZZ_IO_SOURCES}
               ${PROJECT_BINARY_DIR}/io/generated/embedded_resources.cc)
target_include_directories(fuzz_bench_suite PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_bench_suite PRIVATE mjls_hri yaml-cpp nlohmann_json::nlohmann_json)

# Gains files (io/src/gains_file.cc: ParseGains with the sign conventions; the
# published tables through paper_results_file.cc).
add_executable(fuzz_gains_file gains_file_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/gains_file.cc
               ${PROJECT_SOURCE_DIR}/io/src/paper_results_file.cc ${MJLS_FUZZ_IO_SOURCES}
               ${PROJECT_BINARY_DIR}/io/generated/embedded_resources.cc)
target_include_directories(fuzz_gains_file PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_gains_file PRIVATE mjls_hri yaml-cpp nlohmann_json::nlohmann_json)

# Tune histories (io/src/tune_history.cc: ParseHistory, HistoryRow) of one tuning
# problem; of mjls::tuning only the problem and its evaluator (no NLopt, no Ipopt).
add_executable(fuzz_tune_history tune_history_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/tune_history.cc
               ${PROJECT_SOURCE_DIR}/io/src/scenario_file.cc ${PROJECT_SOURCE_DIR}/tuning/src/problem.cc
               ${PROJECT_SOURCE_DIR}/tuning/src/evaluator.cc ${MJLS_FUZZ_IO_SOURCES}
               ${PROJECT_BINARY_DIR}/io/generated/embedded_resources.cc)
target_include_directories(fuzz_tune_history PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/tuning/include)
target_link_libraries(fuzz_tune_history PRIVATE mjls_hri yaml-cpp nlohmann_json::nlohmann_json)

# MAT logs (io/src/mat_file.cc: ReadLogMat with V5Damage; matio loaded at run time
# by io/src/matio_library.cc, as in mjls; MATIO_* and MJLS_MATIO_SONAME come from io/).
find_package(ZLIB REQUIRED)
add_executable(fuzz_mat_log mat_log_fuzz.cc ${PROJECT_SOURCE_DIR}/io/src/mat_file.cc
               ${PROJECT_SOURCE_DIR}/io/src/matio_library.cc ${PROJECT_SOURCE_DIR}/io/src/mat_variables.cc
               ${PROJECT_SOURCE_DIR}/io/src/child_process.cc
               ${PROJECT_SOURCE_DIR}/identification/src/log.cc ${MJLS_FUZZ_IO_SOURCES})
target_include_directories(fuzz_mat_log PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/io/src
                           ${PROJECT_SOURCE_DIR}/identification/include ${MATIO_INCLUDE_DIRS})
target_link_libraries(fuzz_mat_log PRIVATE mjls_core yaml-cpp nlohmann_json::nlohmann_json ZLIB::ZLIB
                      ${CMAKE_DL_LIBS})
target_compile_definitions(fuzz_mat_log PRIVATE "MJLS_MATIO_SONAME=\"${MJLS_MATIO_SONAME}\"")

# The Python module's argument checks (python/argument_checks.cc: shapes, sizes, values and the
# CSV of a dict of log columns, read back by identification::ParseLogCsv), without Python.
add_executable(fuzz_python_arguments python_arguments_fuzz.cc ${PROJECT_SOURCE_DIR}/python/argument_checks.cc
               ${PROJECT_SOURCE_DIR}/identification/src/log.cc ${MJLS_FUZZ_IO_SOURCES})
target_include_directories(fuzz_python_arguments PRIVATE ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/python
                           ${PROJECT_SOURCE_DIR}/identification/include)
target_link_libraries(fuzz_python_arguments PRIVATE mjls_core yaml-cpp nlohmann_json::nlohmann_json)

foreach(t fuzz_log_csv fuzz_problem_file fuzz_scenario_file fuzz_bench_suite fuzz_gains_file fuzz_tune_history fuzz_mat_log
        fuzz_python_arguments)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/io/include)
  target_compile_features(${t} PRIVATE cxx_std_17)
  target_compile_options(${t} PRIVATE ${MJLS_FUZZ_FLAGS})
  target_link_options(${t} PRIVATE ${MJLS_FUZZ_FLAGS})
endforeach()
