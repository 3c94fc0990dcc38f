setloc_add_test(test_sivia
  SOURCES box_test.cpp lattice_test.cpp expr_test.cpp paver_test.cpp components_test.cpp
          separator_test.cpp fast_interval_test.cpp memory_test.cpp
  LIBS setloc::sivia TBB::tbb quadmath)
# The rounding-mode test must run its arithmetic in the mode it sets; __float128 is GNU.
set_source_files_properties(fast_interval_test.cpp PROPERTIES
  COMPILE_OPTIONS "-frounding-math;-Wno-pedantic")
