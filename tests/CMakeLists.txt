find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (CompareMatrices and friends). Links only mjls::core (with
# its non-installed kernels, which the tests check), so that tests/core depends
# on nothing above it.
add_library(mjls_test_utils INTERFACE)
target_include_directories(mjls_test_utils INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mjls_test_utils INTERFACE mjls::core mjls_core_internal GTest::gtest GTest::gtest_main)

# mjls_add_test(NAME name SOURCES a.cc... [LIBS libs...] [LABELS labels...] [CLI])
# One executable per test file; CTest runs each GoogleTest case separately.
# CLI: the test runs the `mjls` binary (RunMjls) and so depends on it; only
# tests/apps uses it.
function(mjls_add_test)
  cmake_parse_arguments(T "CLI" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE mjls_test_utils ${T_LIBS})
  target_compile_definitions(${T_NAME} PRIVATE MJLS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_CLI)
    target_compile_definitions(${T_NAME} PRIVATE MJLS_BINARY="$<TARGET_FILE:mjls>")
    add_dependencies(${T_NAME} mjls)
  endif()
  if(T_LABELS)
    gtest_discover_tests(${T_NAME} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# One folder per library, mirroring the source tree. MJLS_TEST_DIRS: the
# folders built and run (all by default; the sanitize preset builds a subset).
set(MJLS_TEST_DIRS "core;hri;identification;tuning;apps" CACHE STRING "Test folders under tests/ to build")
foreach(dir ${MJLS_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(MJLS_PYTHON_ENABLED)
  add_subdirectory(python)
endif()

# `cmake --install` and examples/cpp built against the installed package (label install).
add_subdirectory(install)
