# Kernels of the robustness study (issue 3): closed-loop radii and one study test.
mjls_add_benchmark(analysis_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/analysis_benchmark.cc mjls::hri)
# The paper's problem with our robot estimates (shared with the tests).
target_include_directories(analysis_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/hri)
target_link_libraries(analysis_benchmark PRIVATE mjls_core_internal)
