find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Everything of the command but main(): parsing, formatting, subcommands.
# A library so that tests and fuzz targets reach the readers directly.
add_library(setloc_cli STATIC
  cli/choice.cpp
  cli/common.cpp
  cli/csv.cpp
  cli/figure.cpp
  cli/gdop_map.cpp
  cli/help_topics.cpp
  cli/line_reader.cpp
  cli/locate.cpp
  cli/locate_summary.cpp
  cli/map_figure.cpp
  cli/picture.cpp
  cli/scene_json.cpp
  cli/simulate2d.cpp
  cli/study3d.cpp
  cli/triangulate.cpp)
# Position independent: the Python module links it into a shared object.
set_target_properties(setloc_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(setloc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(setloc_cli PUBLIC setloc::setloc CLI11::CLI11 nlohmann_json::nlohmann_json
                      PNG::PNG)
# The figures (cli/figure.cpp); the core library and its package know nothing of Cairo.
target_link_libraries(setloc_cli PRIVATE PkgConfig::CAIRO)
setloc_target_defaults(setloc_cli)

add_executable(setloc_tool main.cpp)
set_target_properties(setloc_tool PROPERTIES OUTPUT_NAME setloc)
target_link_libraries(setloc_tool PRIVATE setloc_cli)
setloc_target_defaults(setloc_tool)

if(SETLOC_INSTALL)
  install(TARGETS setloc_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
