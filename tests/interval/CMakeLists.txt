setloc_add_test(test_interval
  SOURCES interval_arith_test.cpp interval_trig_test.cpp interval_build_test.cpp interval_decimal_test.cpp
          interval_matrix_test.cpp contraction_probe.cpp
  LIBS setloc::interval Eigen3::Eigen TBB::tbb quadmath)
# __float128 literals (1.0Q, M_PIq) are a GNU extension.
target_compile_options(test_interval PRIVATE -Wno-pedantic)
