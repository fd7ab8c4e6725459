mjls_add_test(NAME identification_log_test SOURCES log_test.cc LIBS mjls::identification)
# The chain from labels against counts made by hand (3 modes: a transposed count shows).
mjls_add_test(NAME identification_transition_estimate_test SOURCES transition_estimate_test.cc
              LIBS mjls::identification)
mjls_add_test(NAME identification_identify_test SOURCES identify_test.cc LIBS mjls::identification)
mjls_add_test(NAME identification_synthetic_test SOURCES synthetic_test.cc LIBS mjls::identification)
mjls_add_test(NAME identification_calibration_test SOURCES calibration_test.cc LIBS mjls::identification)
# Monte Carlo: CI coverage over repeated seeded noisy logs, and the held-out acceptance logs.
mjls_add_test(NAME identification_coverage_test SOURCES coverage_test.cc LIBS mjls::identification
              LABELS slow)
# Unlabeled logs (HMM/EM); also the private HMM recursions (identification/src/hmm.h).
mjls_add_test(NAME identification_switching_test SOURCES switching_test.cc LIBS mjls::identification)
target_include_directories(identification_switching_test PRIVATE ${PROJECT_SOURCE_DIR}/identification/src)
# The bootstrap's spread against the spread over independent logs (12 fits + 16 bootstrap fits).
mjls_add_test(NAME identification_switching_bootstrap_test SOURCES switching_bootstrap_test.cc LIBS mjls::identification)
# The private segment-wise QR of identify's covariance and rank test (identification/src/segment_qr.h).
mjls_add_test(NAME identification_segment_qr_test SOURCES segment_qr_test.cc LIBS mjls::identification)
target_include_directories(identification_segment_qr_test PRIVATE ${PROJECT_SOURCE_DIR}/identification/src)
# The private load model (identification/src/load_model.h) against closed forms it shares nothing with.
mjls_add_test(NAME identification_load_model_test SOURCES load_model_test.cc LIBS mjls::identification)
target_include_directories(identification_load_model_test PRIVATE ${PROJECT_SOURCE_DIR}/identification/src)
# Unlabeled logs with per-step Markov switching (issue 28): 2 and 3 modes, two robots, --modes auto.
mjls_add_test(NAME identification_switching_markov_test SOURCES switching_markov_test.cc LIBS mjls::identification
              LABELS slow)
# The output-error cost's Jacobian (Jets) against central differences of the simulation (issue 29).
mjls_add_test(NAME identification_output_error_jacobian_test SOURCES output_error_jacobian_test.cc
              LIBS mjls::identification)
target_include_directories(identification_output_error_jacobian_test PRIVATE ${PROJECT_SOURCE_DIR}/identification/src)
# Coverage of identify's intervals on logs of an independent simulator with the noise structures of
# real logs (issue 27); the one-structure-at-a-time diagnosis is a disabled test of the same binary.
mjls_add_test(NAME identification_independent_coverage_test SOURCES independent_coverage_test.cc
              LIBS mjls::identification LABELS slow)
# The one entry point of identify (labels, HMM, bootstrap policy) against its parts.
mjls_add_test(NAME identification_session_test SOURCES session_test.cc LIBS mjls::identification)
