# The Python module through Python's unittest, against the command's own output.
if(TARGET setloc_python AND TARGET setloc_tool)
  add_test(NAME python_setloc_module
           COMMAND ${Python_EXECUTABLE} -m unittest discover -v
                   -s ${CMAKE_CURRENT_SOURCE_DIR} -p "test_*.py")
  set_tests_properties(python_setloc_module PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:setloc_python>;SETLOC_BINARY=$<TARGET_FILE:setloc_tool>;SETLOC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
