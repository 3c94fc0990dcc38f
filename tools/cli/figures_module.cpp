// The entry point of the figures module (drawing.hpp): the table of what it draws.
#include "cli/drawing.hpp"
#include "cli/render.hpp"

extern "C" __attribute__((visibility("default"))) const setloc::cli::DrawingModule*
setloc_figures_v1() {
  using namespace setloc::cli;
  static const DrawingModule table{1, &render_map, &render_locate_picture, &render_bar_chart,
                                   &render_scatter};
  return &table;
}
