// The charts of `setloc study3d` (part of the figures module, render.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cli/figure.hpp"
#include "cli/render.hpp"

namespace setloc::cli {
namespace {

constexpr double kW = 640, kH = 420;
constexpr Rect kArea{78, 46, 540, 306};
constexpr Colour kBars = Colour::rgb8(31, 119, 180);

}  // namespace

// Bars of counts per integer value lo..hi.
void render_bar_chart(const std::vector<int>& values, const std::string& title,
                      const std::string& xlabel, const std::string& path) {
  Figure f(kW, kH);
  f.title(title, kArea.x + 0.5 * kArea.w, 12.0);
  const int lo = values.empty() ? 0 : *std::min_element(values.begin(), values.end());
  const int hi = values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  std::vector<int> count(static_cast<std::size_t>(hi - lo + 1), 0);
  for (int v : values) ++count[static_cast<std::size_t>(v - lo)];
  const int top = std::max(1, *std::max_element(count.begin(), count.end()));
  Axis x{lo - 0.5, hi + 0.5, xlabel};
  // Every value labelled while they fit, else the nice ones.
  if (count.size() <= 20) {
    for (int v = lo; v <= hi; ++v) x.ticks.push_back({static_cast<double>(v), std::to_string(v)});
  }
  const Plot p = f.plot(kArea, std::move(x), {0.0, top * 1.12, "scenes"});
  for (std::size_t i = 0; i < count.size(); ++i) {
    if (count[i] == 0) continue;
    const double v = lo + static_cast<double>(i);
    p.box(v - 0.4, v + 0.4, 0.0, count[i], kBars, {kBars.alpha(0.0), 0.0});
    p.text(v, count[i], 0.0, -4.0, std::to_string(count[i]), {10.0, kBlack, Anchor::kMiddle});
  }
  p.frame();
  f.write(path, FigureFormat::kPng);
}

// Log-log scatter of y against x.
void render_scatter(const std::vector<double>& xs, const std::vector<double>& ys,
                    const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::string& path) {
  Figure f(kW, kH);
  f.title(title, kArea.x + 0.5 * kArea.w, 12.0);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  const auto usable = [&](std::size_t i) {
    return xs[i] > 0 && ys[i] > 0 && std::isfinite(xs[i]) && std::isfinite(ys[i]);
  };
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!usable(i)) continue;
    x0 = std::min(x0, std::log10(xs[i])), x1 = std::max(x1, std::log10(xs[i]));
    y0 = std::min(y0, std::log10(ys[i])), y1 = std::max(y1, std::log10(ys[i]));
  }
  if (!(x1 >= x0 && y1 >= y0)) x0 = y0 = 0.0, x1 = y1 = 1.0;
  // Whole decades, at least one.
  x0 = std::floor(x0), x1 = std::max(std::ceil(x1), x0 + 1.0);
  y0 = std::floor(y0), y1 = std::max(std::ceil(y1), y0 + 1.0);
  const Plot p = f.plot(kArea, {std::pow(10.0, x0), std::pow(10.0, x1), xlabel, true},
                        {std::pow(10.0, y0), std::pow(10.0, y1), ylabel, true});
  const Colour dot = Colour::rgb8(214, 39, 40);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (usable(i)) p.disc(xs[i], ys[i], 2.2, dot.alpha(0.7), {kNone, 0.0});
  }
  p.frame();
  f.write(path, FigureFormat::kPng);
}

}  // namespace setloc::cli
