mjls_add_benchmark(core_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/core_benchmark.cc)
