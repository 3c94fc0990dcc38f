setloc_add_test(test_p3p SOURCES p3p_test.cpp cubic_test.cpp LIBS setloc::setloc)
# The cubic solver's private header (src/p3p/cubic.hpp).
target_include_directories(test_p3p PRIVATE ${PROJECT_SOURCE_DIR}/src/p3p)
