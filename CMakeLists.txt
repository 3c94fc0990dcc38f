cmake_minimum_required(VERSION 3.25)
project(setloc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Guaranteed localization of vehicles from beacon angles")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(SETLOC_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SETLOC_TOP_LEVEL ON)
endif()

option(SETLOC_BUILD_TESTS "Build the test suite" ${SETLOC_TOP_LEVEL})
option(SETLOC_BUILD_TOOLS "Build the setloc command" ${SETLOC_TOP_LEVEL})
option(SETLOC_BUILD_BENCHMARKS "Build the benchmarks" ${SETLOC_TOP_LEVEL})
option(SETLOC_INSTALL "Generate the install target" ${SETLOC_TOP_LEVEL})
option(SETLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SETLOC_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(SetlocWarnings)

# The Python module needs pybind11 and the command's library; it is on when
# both are there, and off under the sanitizers (an interpreter cannot load it).
# The interpreter is Debian's python3, for which scripts/bootstrap.sh installs
# python3-dev and python3-numpy, even when another python3 comes first on PATH;
# -DPython_EXECUTABLE=... picks another.
if(NOT DEFINED Python_EXECUTABLE)
  find_program(SETLOC_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(SETLOC_DEBIAN_PYTHON)
    set(Python_EXECUTABLE ${SETLOC_DEBIAN_PYTHON})
  endif()
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(setloc_python_default OFF)
if(pybind11_FOUND AND SETLOC_BUILD_TOOLS AND NOT SETLOC_SANITIZE AND NOT SETLOC_FUZZ)
  set(setloc_python_default ON)
endif()
option(SETLOC_PYTHON "Build the Python module (pybind11)" ${setloc_python_default})

find_package(Boost 1.74 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)

add_subdirectory(interval)
add_subdirectory(sivia)
add_subdirectory(src)

if(SETLOC_BUILD_TOOLS AND EXISTS ${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt)
  add_subdirectory(tools)
endif()
if(SETLOC_PYTHON)
  if(NOT pybind11_FOUND OR NOT TARGET setloc_cli)
    message(FATAL_ERROR "SETLOC_PYTHON needs pybind11 (pybind11-dev) and SETLOC_BUILD_TOOLS")
  endif()
  add_subdirectory(python)
endif()
if(SETLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SETLOC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SETLOC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SETLOC_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY interval/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY sivia/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT setlocTargets NAMESPACE setloc::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setloc)
  configure_package_config_file(cmake/setlocConfig.cmake.in
    ${PROJECT_BINARY_DIR}/setlocConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setloc)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/setlocConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/setlocConfig.cmake
                ${PROJECT_BINARY_DIR}/setlocConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/setloc)
endif()
