# The Python module under Debian's python3 and NumPy (unittest, nothing else),
# next to the CLI it must equal.
# study_humans: the humans a study draws, for the NumPy peer on the same plants (test_numpy_peer).
add_executable(study_humans study_humans.cc)
target_link_libraries(study_humans PRIVATE mjls::hri mjls::io)
foreach(name test_design test_stability test_commands test_identify test_interrupt test_dlqr test_certify
        test_numpy_peer test_scenario_functions)
  add_test(NAME python_${name} COMMAND ${Python3_EXECUTABLE} -m unittest -v ${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MJLS_BINARY=$<TARGET_FILE:mjls>;MJLS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MJLS_STUDY_HUMANS=$<TARGET_FILE:study_humans>")
endforeach()

# The example of the README, without matplotlib here (it skips the plot).
add_test(NAME python_example_design_and_study
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/design_and_study.py --plants 20
                 --grid 3,3 --out ${CMAKE_CURRENT_BINARY_DIR}/example_fig3b.png)
set_tests_properties(python_example_design_and_study PROPERTIES LABELS python TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
