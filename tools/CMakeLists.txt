find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Everything of the command but main() and the drawing: parsing, formatting, subcommands.
# A library so that tests and fuzz targets reach the readers directly.
add_library(setloc_cli STATIC
  cli/choice.cpp
  cli/common.cpp
  cli/csv.cpp
  cli/drawing.cpp
  cli/figure_util.cpp
  cli/gdop_map.cpp
  cli/gsi.cpp
  cli/help_topics.cpp
  cli/import.cpp
  cli/line_reader.cpp
  cli/locate.cpp
  cli/locate_summary.cpp
  cli/progress_line.cpp
  cli/recording.cpp
  cli/recording_csv.cpp
  cli/scene_json.cpp
  cli/simulate2d.cpp
  cli/study3d.cpp
  cli/triangulate.cpp)
set_target_properties(setloc_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(setloc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(setloc_cli PUBLIC setloc::setloc CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${CMAKE_DL_LIBS})
setloc_target_defaults(setloc_cli)

# The figures: the only code that links Cairo and libpng, as a module the command loads the
# first time it draws (cli/drawing.hpp), so that a command that draws nothing starts without
# them. setloc_figures_impl is what the module holds, for tests that draw directly.
add_library(setloc_figures_impl STATIC
  cli/charts.cpp
  cli/figure.cpp
  cli/map_figure.cpp
  cli/picture.cpp)
set_target_properties(setloc_figures_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(setloc_figures_impl PUBLIC setloc_cli PRIVATE PkgConfig::CAIRO PNG::PNG)
setloc_target_defaults(setloc_figures_impl)

add_library(setloc_figures MODULE cli/figures_module.cpp)
set_target_properties(setloc_figures PROPERTIES PREFIX "lib" OUTPUT_NAME setloc_figures
                      CXX_VISIBILITY_PRESET hidden)
target_link_libraries(setloc_figures PRIVATE setloc_figures_impl)
setloc_target_defaults(setloc_figures)

target_compile_definitions(setloc_cli PRIVATE
  SETLOC_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")

add_executable(setloc_tool main.cpp)
set_target_properties(setloc_tool PROPERTIES OUTPUT_NAME setloc)
target_link_libraries(setloc_tool PRIVATE setloc_cli)
add_dependencies(setloc_tool setloc_figures)
setloc_target_defaults(setloc_tool)
# Every symbol bound at start (full RELRO) instead of by the lazy binder inside the first calls,
# the first paving's among them, whose time the results report.
target_link_options(setloc_tool PRIVATE LINKER:-z,now)

if(SETLOC_INSTALL)
  install(TARGETS setloc_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS setloc_figures LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/setloc)
endif()
