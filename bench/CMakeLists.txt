find_package(benchmark REQUIRED)

function(setloc_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE setloc::setloc benchmark::benchmark)
  setloc_target_defaults(${name})
endfunction()

foreach(area IN ITEMS planar sivia p3p locate sites)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}_bench.cpp)
    setloc_add_benchmark(bench_${area} ${area}_bench.cpp)
  endif()
endforeach()
