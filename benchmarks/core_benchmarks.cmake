mjls_add_benchmark(core_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/core_benchmark.cc)
# The DESIGN.md cross-check problem (shared with the tests).
target_include_directories(core_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
