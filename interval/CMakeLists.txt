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
setloc_target_defaults(setloc_interval)

if(SETLOC_INSTALL)
  install(TARGETS setloc_interval EXPORT setlocTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
