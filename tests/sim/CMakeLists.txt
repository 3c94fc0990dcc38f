setloc_add_test(test_sim
  SOURCES goniometer_test.cpp singular_set_test.cpp zone_statistics_test.cpp simulate2d_test.cpp
  LIBS setloc::setloc)
