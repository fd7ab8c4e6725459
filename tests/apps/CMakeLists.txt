# The `mjls` command line: file formats, exit codes and end-to-end runs.
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
mjls_add_test(NAME design_command_test SOURCES design_command_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME design_cross_check_test SOURCES design_cross_check_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME scenario_test SOURCES scenario_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME reproduce_command_test SOURCES reproduce_command_test.cc LIBS mjls_apps CLI)
# The radius scales (|λ|, |λ|²) in design/stability outputs; analyze's per-grid-point verdict counts.
mjls_add_test(NAME output_scales_counts_test SOURCES output_scales_counts_test.cc LIBS nlohmann_json::nlohmann_json CLI)
# analyze --figures and tune --figures (issue 25).
mjls_add_test(NAME command_figures_test SOURCES command_figures_test.cc LIBS mjls_apps CLI)
# The figures and the report as a reviewer reads them (issue 25).
mjls_add_test(NAME reproduce_figures_test SOURCES reproduce_figures_test.cc LIBS mjls_apps CLI)
mjls_add_test(NAME reliability_test SOURCES reliability_test.cc LIBS mjls_apps yaml-cpp CLI)
# Round trips between commands: output paths, gain signs, tuned controllers, mode order, the chain's time scale.
mjls_add_test(NAME round_trip_test SOURCES round_trip_test.cc LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)
mjls_add_test(NAME calibrate_command_test SOURCES calibrate_command_test.cc
              LIBS nlohmann_json::nlohmann_json CLI)
mjls_add_test(NAME tune_command_test SOURCES tune_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)
mjls_add_test(NAME identification_command_test SOURCES identify_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)
# MATLAB files: the reader and writer (mat_file_test), and through the binary
# (.mat logs, --columns, --mat of design, analyze and identify).
mjls_add_test(NAME mat_file_test SOURCES mat_file_test.cc LIBS mjls_apps PkgConfig::MATIO)
# mat_file_test uses matio through io's private handles (io/src/matio_library.h).
target_include_directories(mat_file_test PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
# The size bounds of input files and of `mjls stability` (issue 26).
mjls_add_test(NAME input_bounds_test SOURCES input_bounds_test.cc CLI)
# The reader process of MAT logs (io/src/child_process.h).
mjls_add_test(NAME child_process_test SOURCES child_process_test.cc LIBS mjls_apps)
target_include_directories(child_process_test PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
mjls_add_test(NAME mat_command_test SOURCES mat_command_test.cc LIBS mjls_apps PkgConfig::MATIO CLI)
target_include_directories(mat_command_test PRIVATE ${PROJECT_SOURCE_DIR}/io/src)
# mjls loads matio (and HDF5's 30-odd dependencies) at the first MAT file, not at start-up.
# ldd failing is a failure (before, no output meant no matio).
add_test(NAME mjls_starts_without_matio
         COMMAND sh -c "out=$(ldd \"$1\") || exit 1; echo \"$out\" | grep -q libc && ! echo \"$out\" | grep -qE 'libmatio|libhdf5'"
                 sh $<TARGET_FILE:mjls>)
mjls_add_test(NAME identify_unlabeled_command_test SOURCES identify_unlabeled_command_test.cc
              LIBS nlohmann_json::nlohmann_json yaml-cpp CLI)

# MPI builds: `mpirun -np 2 mjls analyze|tune` writes the files one process
# writes (bit for bit; wall-clock lines aside). Label mpi.
if(MJLS_MPI_ENABLED AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi_bit_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_bit_identity.sh $<TARGET_FILE:mjls> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi_bit_identity)
  set_tests_properties(mpi_bit_identity PROPERTIES LABELS mpi TIMEOUT 300)
endif()

# The published gains (Tables 3 and 5) on the default robot: mjls against the
# independent NumPy study (benchmarks/peers), stable fractions within ±0.03.
# Debian's python3 with NumPy and PyYAML (scripts/setup.sh installs them).
set(MJLS_PEER_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with NumPy and PyYAML for the peer tests")
add_test(NAME published_gains_numpy_peer
         COMMAND ${MJLS_PEER_PYTHON} ${PROJECT_SOURCE_DIR}/benchmarks/peers/check_published_gains.py
                 --mjls $<TARGET_FILE:mjls> --scenario ${PROJECT_SOURCE_DIR}/scenarios/srpar_paper.yaml
                 --plants 300 --tolerance 0.03 --out ${CMAKE_CURRENT_BINARY_DIR}/published_gains_peer)
# About 10 s of CPU, but 30-70 s of wall time on a loaded 2-core machine: label slow.
set_tests_properties(published_gains_numpy_peer PROPERTIES LABELS slow TIMEOUT 300)

# Bring your own system: problem-file forms, `mjls stability` and `mjls export`.
mjls_add_test(NAME problem_file_test SOURCES problem_file_test.cc LIBS mjls_apps)
mjls_add_test(NAME flag_names_test SOURCES flag_names_test.cc LIBS mjls_apps)
mjls_add_test(NAME system_commands_test SOURCES system_commands_test.cc LIBS mjls_apps CLI)

# Byte-identical reruns of every output (wall-clock fields aside): reproduce, analyze, design,
# calibrate, simulate, identify, stability, export.
add_test(NAME rerun_identity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rerun_identity.sh $<TARGET_FILE:mjls>
                                     ${CMAKE_CURRENT_BINARY_DIR}/rerun_identity)
set_tests_properties(rerun_identity PROPERTIES LABELS slow TIMEOUT 600)
# The hostile-input campaign (scripts/hostile_inputs.sh): the built `mjls`,
# end to end, on one case per class of issue 11 (exit code, one-line message,
# no partial output); fails unless every case passes. About 180 runs of mjls:
# 1-2 min of wall time on an idle 2-core machine, 8 min on a loaded one: label slow.
add_test(NAME hostile_inputs COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/hostile_inputs.sh $<TARGET_FILE:mjls>)
set_tests_properties(hostile_inputs PROPERTIES LABELS slow TIMEOUT 1500)
mjls_add_test(NAME certify_command_test SOURCES certify_command_test.cc LIBS nlohmann_json::nlohmann_json CLI)
mjls_add_test(NAME personalize_command_test SOURCES personalize_command_test.cc LIBS nlohmann_json::nlohmann_json CLI)
# `mjls bench`: reproduce's and tune's numbers bit for bit, the same bytes twice, bad suites.
mjls_add_test(NAME bench_command_test SOURCES bench_command_test.cc LIBS mjls_apps yaml-cpp CLI)
mjls_add_test(NAME bench_paper_test SOURCES bench_paper_test.cc LIBS nlohmann_json::nlohmann_json CLI LABELS slow)
