// The charts of `setloc study3d`, drawn by the figures module (drawing.hpp).
#pragma once

#include <string>
#include <vector>

namespace setloc::cli {

// Bars of counts per integer value, as a PNG.
void write_bar_chart(const std::vector<int>& values, const std::string& title,
                     const std::string& xlabel, const std::string& path);

// Log-log scatter of y against x, as a PNG.
void write_scatter(const std::vector<double>& xs, const std::vector<double>& ys,
                   const std::string& title, const std::string& xlabel, const std::string& ylabel,
                   const std::string& path);

}  // namespace setloc::cli
