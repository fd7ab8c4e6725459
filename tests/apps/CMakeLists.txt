# The `mjls` command line: file formats, exit codes and end-to-end runs.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
mjls_add_test(NAME design_command_test SOURCES design_command_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME design_cross_check_test SOURCES design_cross_check_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME scenario_test SOURCES scenario_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME reproduce_command_test SOURCES reproduce_command_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME calibrate_command_test SOURCES calibrate_command_test.cc
              LIBS nlohmann_json::nlohmann_json CLI)
mjls_add_test(NAME tune_command_test SOURCES tune_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)
mjls_add_test(NAME identification_command_test SOURCES identify_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)

# MPI builds: `mpirun -np 2 mjls analyze|tune` writes the files one process
# writes (bit for bit; wall-clock lines aside). Label mpi.
if(MJLS_MPI_ENABLED AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_bit_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_bit_identity.sh $<TARGET_FILE:mjls> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_bit_identity)
  set_tests_properties(mpi_bit_identity PROPERTIES LABELS mpi TIMEOUT 300)
endif()
