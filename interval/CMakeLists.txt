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
# bytes by default, 32 under -mavx or -march=native. A consumer built with other flags than the
# library would read its structures at other offsets (a hunt's -mavx consumer: garbage counts, then
# a crash). The alignment is therefore pinned for the library and everything linking it, and
# setloc/eigen.hpp (which every public header with an Eigen type includes) refuses to compile
# without it.
target_compile_definitions(setloc_interval PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
setloc_target_defaults(setloc_interval)

if(SETLOC_INSTALL)
  install(TARGETS setloc_interval EXPORT setlocTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
