# Installs the project into a scratch prefix, then configures, builds and runs
# examples/consumer against that install tree with find_package(setloc CONFIG),
# and imports the installed Python module when it is built.
if(SETLOC_INSTALL)
  add_test(NAME PackageConsumerBuildsAgainstTheInstallTree
           COMMAND ${CMAKE_COMMAND}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                   -DGENERATOR=${CMAKE_GENERATOR}
                   "-DPYTHON=$<$<TARGET_EXISTS:setloc_python>:${Python_EXECUTABLE}>"
                   -DPYTHON_DIR=${SETLOC_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(PackageConsumerBuildsAgainstTheInstallTree PROPERTIES TIMEOUT 600)
endif()
