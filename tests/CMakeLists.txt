find_package(GTest REQUIRED)
include(GoogleTest)

# setloc_add_test(NAME SOURCES... [LIBS ...]): one gtest executable per area.
function(setloc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  setloc_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

set(SETLOC_TEST_AREAS "interval;planar;sivia;p3p;locate;gdop;sim;cli;package;python" CACHE STRING
    "Test folders to build (all by default)")
foreach(area IN LISTS SETLOC_TEST_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
