# mjls::tuning: the optimizers on problems with known optima, and the SRPAR
# evaluator against direct computations.
mjls_add_test(NAME tuning_optimizer_test SOURCES optimizer_test.cc LIBS mjls::tuning)
mjls_add_test(NAME tuning_evaluator_test SOURCES evaluator_test.cc LIBS mjls::tuning)
target_include_directories(tuning_evaluator_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/hri)
