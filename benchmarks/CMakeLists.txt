find_package(benchmark REQUIRED)

# mjls_add_benchmark(name source libs...)
function(mjls_add_benchmark name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE mjls::core benchmark::benchmark ${ARGN})
endfunction()

foreach(file IN ITEMS core_benchmarks.cmake identification_benchmarks.cmake analysis_benchmarks.cmake)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
    include(${CMAKE_CURRENT_SOURCE_DIR}/${file})
  endif()
endforeach()
