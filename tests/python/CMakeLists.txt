# The Python module through Python's unittest, against the command's own output.
if(TARGET setloc_python AND TARGET setloc_tool)
  add_test(NAME python_setloc_module
           COMMAND ${Python_EXECUTABLE} -m unittest discover -v
                   -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
  set_tests_properties(python_setloc_module PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:setloc_python>;SETLOC_BINARY=$<TARGET_FILE:setloc_tool>;SETLOC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The hand-off example: an EKF started from setloc.locate's pose and covariance stays
# consistent (>= 95% of the steps with every error component within 3 sigma).
if(TARGET setloc_python)
  add_test(NAME python_ekf_handoff_stays_within_three_sigma
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/ekf_handoff.py
                   --seed 1 --check --svg ${CMAKE_CURRENT_BINARY_DIR}/ekf_handoff.svg)
  set_tests_properties(python_ekf_handoff_stays_within_three_sigma PROPERTIES
    TIMEOUT 300 ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:setloc_python>")
endif()
