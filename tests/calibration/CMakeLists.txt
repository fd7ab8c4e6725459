# Calibration of the robot constants (identification/calibration.h), the
# derived RR uncertainty (core/uncertainty_bound.h) and `mjls calibrate`.
mjls_add_test(NAME uncertainty_bound_test SOURCES uncertainty_bound_test.cc)
if(TARGET mjls::identification)
  mjls_add_test(NAME calibration_test SOURCES calibration_test.cc LIBS mjls::identification)
endif()
find_package(nlohmann_json 3 REQUIRED)
mjls_add_test(NAME calibrate_command_test SOURCES calibrate_command_test.cc
              LIBS nlohmann_json::nlohmann_json)
