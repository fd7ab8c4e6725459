# Tests of the reproduction pipeline (issue 3): robustness study, interaction
# simulation, scenario files, `mjls analyze` and `mjls reproduce`.
mjls_add_test(NAME robustness_test SOURCES robustness_test.cc)
mjls_add_test(NAME interaction_test SOURCES interaction_test.cc)
mjls_add_test(NAME scenario_test SOURCES scenario_test.cc LIBS mjls_apps)
mjls_add_test(NAME reproduce_command_test SOURCES reproduce_command_test.cc LIBS mjls_apps)
