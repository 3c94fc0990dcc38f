setloc_add_test(test_locate
  SOURCES distance_constraint_test.cpp measurement_test.cpp pose_test.cpp locate_test.cpp
          observer_test.cpp near_zero_test.cpp near_beacon_test.cpp distance_set_test.cpp
          set_observer_test.cpp angles_test.cpp survey_errors_test.cpp covariance_test.cpp
          many_beacons_test.cpp lazy_table_test.cpp
  LIBS setloc::setloc quadmath)
# The engine's private search box and prediction (src/locate/prediction.hpp).
target_include_directories(test_locate PRIVATE ${PROJECT_SOURCE_DIR}/src/locate)
# __float128 literals are a GNU extension.
target_compile_options(test_locate PRIVATE -Wno-pedantic)
