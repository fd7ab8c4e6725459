# Included by benchmarks/CMakeLists.txt.
if(TARGET mjls::identification)
  mjls_add_benchmark(identification_benchmark identification_benchmark.cc mjls::identification)
endif()
