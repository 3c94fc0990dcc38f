# libFuzzer targets (clang only): configure with -DSETLOC_FUZZ=ON
# -DCMAKE_CXX_COMPILER=clang++. Each links the project built with
# -fsanitize=fuzzer-no-link,address,undefined.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SETLOC_FUZZ needs clang (libFuzzer)")
endif()

function(setloc_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE setloc_cli)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  setloc_target_defaults(${name})
endfunction()

setloc_add_fuzzer(fuzz_csv fuzz_csv.cpp)
setloc_add_fuzzer(fuzz_scene fuzz_scene.cpp)
setloc_add_fuzzer(fuzz_solvers fuzz_solvers.cpp)
setloc_add_fuzzer(fuzz_gsi fuzz_gsi.cpp)
setloc_add_fuzzer(fuzz_recording_csv fuzz_recording_csv.cpp)
