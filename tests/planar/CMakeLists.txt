setloc_add_test(test_planar
  SOURCES
    batch_test.cpp
    configurations_test.cpp
    covariance_test.cpp
    degenerate_test.cpp
    fast_trig_test.cpp
    ggt_test.cpp
    random_scenes_test.cpp
    rounded_bearings_test.cpp
    total_test.cpp
  LIBS setloc::setloc)
# fast_trig_test.cpp checks the solvers' private kernels in src/planar/.
target_include_directories(test_planar PRIVATE ${PROJECT_SOURCE_DIR}/src)
