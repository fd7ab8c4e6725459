if(NOT TARGET mjls::identification)
  return()
endif()

mjls_add_test(NAME identification_log_test SOURCES log_test.cc LIBS mjls::identification)
mjls_add_test(NAME identification_identify_test SOURCES identify_test.cc LIBS mjls::identification)
mjls_add_test(NAME identification_synthetic_test SOURCES synthetic_test.cc LIBS mjls::identification)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
mjls_add_test(NAME identification_command_test SOURCES identify_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp)
# Monte Carlo: CI coverage over repeated seeded noisy logs, and the held-out acceptance logs.
mjls_add_test(NAME identification_coverage_test SOURCES coverage_test.cc LIBS mjls::identification
              LABELS slow)
