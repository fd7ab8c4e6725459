# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DCXX_COMPILER=...]
#       [-DCXX_LAUNCHER=...] -P install_examples.cmake
# Installs BUILD_DIR into WORK_DIR/prefix, checks that every public header is
# installed and reachable from its library's umbrella header and that none
# declares an internal namespace, then builds and
# runs examples/cpp against that prefix. Fails on the first step that fails.
cmake_minimum_required(VERSION 3.16)

foreach(var BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "install_examples: -D${var}=<path> is required")
  endif()
endforeach()

# Runs a command; on failure prints its output and stops.
function(run_step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_examples: ${name} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(examples_build "${WORK_DIR}/examples")
file(REMOVE_RECURSE "${WORK_DIR}")

run_step("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")

# The umbrella headers: one per library, naming each of its public headers.
foreach(lib core hri identification tuning)
  set(umbrella "${prefix}/include/mjls/${lib}.h")
  if(NOT EXISTS "${umbrella}")
    message(FATAL_ERROR "install_examples: umbrella header ${umbrella} not installed")
  endif()
  file(READ "${umbrella}" text)
  file(GLOB headers RELATIVE "${prefix}/include" "${prefix}/include/mjls/${lib}/*.h")
  if(NOT headers)
    message(FATAL_ERROR "install_examples: no public header installed in ${prefix}/include/mjls/${lib}/")
  endif()
  foreach(header ${headers})
    string(FIND "${text}" "#include \"${header}\"" position)
    if(position EQUAL -1)
      message(FATAL_ERROR "install_examples: ${umbrella} does not include \"${header}\"")
    endif()
  endforeach()
endforeach()
message(STATUS "umbrella headers: ok")

# The installed headers are the API: no kernel namespace (core/internal is not installed).
file(GLOB_RECURSE installed_headers "${prefix}/include/mjls/*.h")
foreach(header ${installed_headers})
  file(STRINGS "${header}" internal_lines REGEX "namespace [a-z:]*internal")
  if(internal_lines)
    message(FATAL_ERROR "install_examples: ${header} declares an internal namespace: ${internal_lines}")
  endif()
endforeach()
message(STATUS "no internal namespace installed: ok")

set(configure_args -S "${SOURCE_DIR}/examples/cpp" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(CXX_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_LAUNCHER})
endif()
# A missing dependency is one clear sentence from find_package, not a CMake
# error inside the package's files: hide every pkg-config module (Ipopt).
file(MAKE_DIRECTORY "${WORK_DIR}/no-pkgconfig")
execute_process(COMMAND "${CMAKE_COMMAND}" -E env PKG_CONFIG_PATH= PKG_CONFIG_LIBDIR=${WORK_DIR}/no-pkgconfig
    "${CMAKE_COMMAND}" ${configure_args} -B "${WORK_DIR}/no-ipopt"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "pkg-config finds no 'ipopt' module")
  message(FATAL_ERROR "install_examples: without Ipopt, find_package(mjls) should fail naming it (${rc}):\n${out}\n${err}")
endif()
message(STATUS "find_package(mjls) without Ipopt: fails naming it, ok")

run_step("configure examples/cpp" "${CMAKE_COMMAND}" ${configure_args} -B "${examples_build}")

# find_package must have taken the package from the prefix, not the build tree.
file(STRINGS "${examples_build}/CMakeCache.txt" mjls_dir REGEX "^mjls_DIR:")
string(FIND "${mjls_dir}" "${prefix}/" position)
if(position EQUAL -1)
  message(FATAL_ERROR "install_examples: mjls found outside the prefix (${mjls_dir})")
endif()

run_step("build examples/cpp" "${CMAKE_COMMAND}" --build "${examples_build}" --parallel 2)
foreach(program lqr_design identify_simulated)
  run_step("${program}" "${examples_build}/${program}")
  message(STATUS "${step_output}")
endforeach()
