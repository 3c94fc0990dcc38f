# The engine.
add_library(setloc
  core/se3.cpp
  core/version.cpp
  gdop/gdop.cpp
  locate/angles.cpp
  locate/certificate.cpp
  locate/covariance.cpp
  locate/distance_constraint.cpp
  locate/prediction.cpp
  locate/distance_set.cpp
  locate/enclosure.cpp
  locate/locate.cpp
  locate/many_beacons.cpp
  locate/measurement.cpp
  locate/pose.cpp
  locate/scene.cpp
  locate/set_observer.cpp
  locate/target_error.cpp
  p3p/p3p.cpp
  planar/covariance.cpp
  planar/bearings_check.cpp
  planar/fix.cpp
  planar/ggt.cpp
  planar/ggt_reference.cpp
  planar/total.cpp
  sim/simulate2d.cpp
  sim/simulation.cpp
  sim/singular_set.cpp
  sim/zone_statistics.cpp)
set_source_files_properties(core/version.cpp PROPERTIES
                            COMPILE_DEFINITIONS "SETLOC_VERSION=\"${PROJECT_VERSION}\"")
add_library(setloc::setloc ALIAS setloc)
set_target_properties(setloc PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(setloc PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(setloc PUBLIC setloc_interval setloc_sivia Eigen3::Eigen TBB::tbb)
setloc_target_defaults(setloc)

if(SETLOC_INSTALL)
  install(TARGETS setloc EXPORT setlocTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
