if(TARGET setloc_tool)
  setloc_add_test(test_cli
    SOURCES csv_test.cpp triangulate_cli_test.cpp locate_cli_test.cpp
            simulate2d_cli_test.cpp gdop_cli_test.cpp hostile_input_test.cpp study3d_cli_test.cpp
            conventions_cli_test.cpp locate_output_test.cpp help_topics_test.cpp figures_test.cpp
            import_cli_test.cpp ordered_pipeline_test.cpp progress_line_test.cpp
    LIBS setloc_cli setloc_figures_impl)
  target_compile_definitions(test_cli PRIVATE
    SETLOC_BINARY="$<TARGET_FILE:setloc_tool>"
    SETLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli setloc_tool setloc_figures)
endif()

# No shipped text (README.md, docs/, sources, --help) names a path outside the repository.
if(TARGET setloc_tool)
  add_test(NAME cli_no_path_outside_the_repository
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/no_outside_paths.sh $<TARGET_FILE:setloc_tool>
                   ${PROJECT_SOURCE_DIR})
endif()
