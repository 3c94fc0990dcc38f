if(TARGET setloc_tool)
  setloc_add_test(test_cli
    SOURCES csv_test.cpp triangulate_cli_test.cpp locate_cli_test.cpp
            simulate2d_cli_test.cpp gdop_cli_test.cpp hostile_input_test.cpp study3d_cli_test.cpp
            conventions_cli_test.cpp locate_output_test.cpp help_topics_test.cpp
    LIBS setloc_cli)
  target_compile_definitions(test_cli PRIVATE
    SETLOC_BINARY="$<TARGET_FILE:setloc_tool>"
    SETLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli setloc_tool)
endif()
