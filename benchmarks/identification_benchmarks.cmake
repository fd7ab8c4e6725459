# Included by benchmarks/CMakeLists.txt.
mjls_add_benchmark(identification_benchmark identification_benchmark.cc mjls::identification)
