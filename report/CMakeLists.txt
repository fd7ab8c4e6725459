# mjls::report: what a study's outputs are made of, below the command line: the number
# formatting and study tables (report.h), the figures and their one style (figures.h,
# figure_style.h), the reproduction of the paper (reproduce.h: Reproduce, its report.md and
# results.json), the shipped tuned designs (tuned_designs.h) and the bench runner (bench.h:
# RunBench). The CLI (apps/) keeps flags, progress, output staging and printing.
# Not installed, like mjls::io below it: its users are the CLI and the tests.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(mjls_report STATIC
  src/report.cc
  src/figure_style.cc
  src/figures.cc
  src/reproduce.cc
  src/reproduce_report.cc
  src/scoreboard.cc
  src/tuned_designs.cc
  src/bench.cc
  src/tune_figures.cc
)
add_library(mjls::report ALIAS mjls_report)
target_compile_features(mjls_report PUBLIC cxx_std_17)
target_include_directories(mjls_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mjls_report PUBLIC mjls::io mjls::hri mjls::tuning nlohmann_json::nlohmann_json
                      PRIVATE yaml-cpp)
target_compile_options(mjls_report PRIVATE -Wall -Wextra)
