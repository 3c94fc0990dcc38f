# The interval core: the only code that sees Boost.Interval, its rounding
# self-check, interval vectors and matrices on Eigen (setloc/interval_matrix.hpp),
# and the exception for bad input (setloc/error.hpp) that every layer above
# throws. Knows nothing of boxes, beacons or files.
add_library(setloc_interval src/interval.cpp src/fp_environment.cpp)
add_library(setloc::interval ALIAS setloc_interval)
set_target_properties(setloc_interval PROPERTIES EXPORT_NAME interval
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(setloc_interval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(setloc_interval PUBLIC Boost::headers Eigen3::Eigen)
# The layout of every public type that holds a fixed-size Eigen matrix (a pose covariance, a
# candidate, a result) depends on Eigen's static alignment, which follows the compiler's flags: 16
# bytes by default, 32 under -mavx or -march=native, 64 under AVX-512. A consumer built with other
# flags than the library would read its structures at other offsets (a hunt's -mavx consumer:
# garbage counts, then a crash). The alignment the library is built with is therefore pinned for
# the library and everything linking it, and recorded in setloc/eigen_alignment.hpp, against which
# setloc/eigen.hpp (included by every public header with an Eigen type) checks each translation
# unit. By default it is the alignment the compiler flags of this build give, so a library built
# with the flags of the other Eigen libraries it is linked with (PCL, GTSAM, Ceres: -march=native
# or not) agrees with them too; SETLOC_EIGEN_STATIC_ALIGN_BYTES sets it.
set(SETLOC_EIGEN_STATIC_ALIGN_BYTES "" CACHE STRING
    "Eigen's static alignment for setloc and its consumers (0, 16, 32 or 64); empty: what the build's flags give")
set(eigen_align "${SETLOC_EIGEN_STATIC_ALIGN_BYTES}")
if(eigen_align STREQUAL "")
  # The flags the library's sources are compiled with, as far as a try-compile can see them:
  # CMAKE_CXX_FLAGS, the build type's, and the compile options a parent project set for this
  # directory (generator expressions left out). A target's own options are not seen: a build that
  # sets -m flags there gives SETLOC_EIGEN_STATIC_ALIGN_BYTES.
  include(CheckCXXSourceCompiles)
  include(CMakePushCheckState)
  cmake_push_check_state(RESET)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
  get_directory_property(dir_options COMPILE_OPTIONS)
  list(FILTER dir_options EXCLUDE REGEX "\\$<")
  string(JOIN " " extra_flags ${CMAKE_CXX_FLAGS_${config}} ${dir_options})
  set(CMAKE_REQUIRED_FLAGS "${extra_flags}")
  set(CMAKE_REQUIRED_LIBRARIES Eigen3::Eigen)
  set(CMAKE_REQUIRED_QUIET ON)
  string(MD5 flags_hash "${CMAKE_CXX_COMPILER};${CMAKE_CXX_FLAGS};${extra_flags};${Eigen3_DIR}")
  foreach(n 64 32 16 0)
    check_cxx_source_compiles(
      "#include <Eigen/Core>\nstatic_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == ${n}, \"\");\nint main() { return 0; }"
      SETLOC_EIGEN_ALIGN_${n}_${flags_hash})
    if(SETLOC_EIGEN_ALIGN_${n}_${flags_hash})
      set(eigen_align ${n})
      break()
    endif()
  endforeach()
  cmake_pop_check_state()
  if(eigen_align STREQUAL "")
    message(FATAL_ERROR "could not find Eigen's static alignment under these flags: set SETLOC_EIGEN_STATIC_ALIGN_BYTES")
  endif()
elseif(NOT eigen_align MATCHES "^(0|16|32|64)$")
  message(FATAL_ERROR "SETLOC_EIGEN_STATIC_ALIGN_BYTES must be 0, 16, 32 or 64, not '${eigen_align}'")
endif()
message(STATUS "setloc: Eigen's static alignment ${eigen_align} bytes, for the library and its consumers")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/eigen_alignment.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/setloc/eigen_alignment.hpp @ONLY)
target_include_directories(setloc_interval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_compile_definitions(setloc_interval PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=${eigen_align})
setloc_target_defaults(setloc_interval)

if(SETLOC_INSTALL)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/setloc/eigen_alignment.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/setloc)
  install(TARGETS setloc_interval EXPORT setlocTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
