# cmake -P script: install, configure the consumer, build it, run it.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
run(${WORK_DIR}/build/locate_example)
run(${WORK_DIR}/build/handoff_example)
# The installed command draws with the installed figures module (lib/setloc), not the build's.
file(REMOVE ${WORK_DIR}/picture.svg)
run(${CMAKE_COMMAND} -E env --unset=SETLOC_FIGURES_MODULE ${prefix}/bin/setloc locate --threads 1
    --picture ${WORK_DIR}/picture.svg --output ${WORK_DIR}/result.json
    ${SOURCE_DIR}/examples/paper001_scene.json)
if(NOT EXISTS ${WORK_DIR}/picture.svg)
  message(FATAL_ERROR "the installed setloc drew no picture")
endif()
if(PYTHON)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
      "import setloc; assert setloc.triangulate([0,0,30,0,15,20], [[10,100,200]]).shape == (1, 4)")
endif()
# A consumer built for AVX (as navigation stacks often are, -march=native) sees the library's
# structures as the library does: the targets pin Eigen's static alignment. Without it, a 6x6
# covariance was 32-byte aligned in the consumer and 16 in the library, and the consumer read
# garbage counts and crashed. Built on x86-64; run where the processor has AVX.
cmake_host_system_information(RESULT platform QUERY OS_PLATFORM)
if(platform MATCHES "x86_64|AMD64|amd64")
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${WORK_DIR}/build-avx -G ${GENERATOR}
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_FLAGS=-mavx)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/build-avx)
  set(cpuinfo "")
  if(EXISTS /proc/cpuinfo)
    file(READ /proc/cpuinfo cpuinfo)
  endif()
  if(cpuinfo MATCHES " avx ")
    run(${WORK_DIR}/build-avx/consumer)
    run(${WORK_DIR}/build-avx/locate_example)
    run(${WORK_DIR}/build-avx/handoff_example)
  endif()
endif()
# The installed headers record the alignment the library was built with, and a translation unit
# that sees another one does not compile: the message says what to do.
if(NOT EXISTS ${prefix}/include/setloc/eigen_alignment.hpp)
  message(FATAL_ERROR "setloc/eigen_alignment.hpp is not installed")
endif()
file(STRINGS ${prefix}/include/setloc/eigen_alignment.hpp built_align
     REGEX "^#define SETLOC_EIGEN_STATIC_ALIGN_BYTES [0-9]+$")
string(REGEX REPLACE ".* " "" built_align "${built_align}")
if(built_align STREQUAL "32")
  set(other_align 16)
else()
  set(other_align 32)
endif()
# A translation unit that defines another alignment itself, before a setloc header.
set(misaligned ${WORK_DIR}/misaligned)
file(MAKE_DIRECTORY ${misaligned})
file(WRITE ${misaligned}/CMakeLists.txt "cmake_minimum_required(VERSION 3.16)
project(misaligned CXX)
find_package(setloc CONFIG REQUIRED)
add_executable(misaligned main.cpp)
target_link_libraries(misaligned PRIVATE setloc::setloc)
")
file(WRITE ${misaligned}/main.cpp "#undef EIGEN_MAX_STATIC_ALIGN_BYTES
#define EIGEN_MAX_STATIC_ALIGN_BYTES ${other_align}
#include \"setloc/locate/locate.hpp\"
int main() { return 0; }
")
run(${CMAKE_COMMAND} -S ${misaligned} -B ${misaligned}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
execute_process(COMMAND ${CMAKE_COMMAND} --build ${misaligned}/build
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "setloc was built with the EIGEN_MAX_STATIC_ALIGN_BYTES")
  message(FATAL_ERROR "a consumer with EIGEN_MAX_STATIC_ALIGN_BYTES=${other_align} against a "
                      "library built with ${built_align} was not refused (${rc}):\n${out}\n${err}")
endif()
