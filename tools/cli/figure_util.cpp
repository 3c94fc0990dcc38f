// The parts of the figures that need no drawing library: colours, file formats and tick values.
// They stay in the command; the drawing is in the figures module (drawing.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "cli/figure.hpp"

namespace setloc::cli {
namespace {

bool ends_with(const std::string& s, const char* tail) {
  const std::size_t n = std::strlen(tail);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != tail[i]) return false;
  }
  return true;
}

}  // namespace

Colour palette(std::size_t i) {
  static constexpr Colour kColours[] = {
      Colour::rgb8(31, 119, 180),  Colour::rgb8(214, 39, 40),  Colour::rgb8(44, 160, 44),
      Colour::rgb8(148, 103, 189), Colour::rgb8(255, 127, 14), Colour::rgb8(140, 86, 75),
      Colour::rgb8(227, 119, 194), Colour::rgb8(23, 190, 207), Colour::rgb8(188, 189, 34),
      Colour::rgb8(127, 127, 127), Colour::rgb8(57, 59, 121),  Colour::rgb8(99, 121, 57)};
  return kColours[i % std::size(kColours)];
}

FigureFormat format_of(const std::string& path, FigureFormat otherwise) {
  if (ends_with(path, ".png")) return FigureFormat::kPng;
  if (ends_with(path, ".svg")) return FigureFormat::kSvg;
  if (ends_with(path, ".pdf")) return FigureFormat::kPdf;
  return otherwise;
}

// ---- Numbers

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(target, 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * decade;
    if (step >= raw) break;
  }
  const double eps = 1e-9 * (hi - lo);
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::fabs(v) < eps ? 0.0 : v);
  }
  return ticks;
}

std::string short_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  std::string s(text);
  const std::size_t e = s.find("e+");
  if (e != std::string::npos) s.erase(e + 1, 1);  // 1e+03 -> 1e03
  const std::size_t z = s.find("e0");
  if (z != std::string::npos) s.erase(z + 1, 1);  // 1e03 -> 1e3
  const std::size_t m = s.find("e-0");
  if (m != std::string::npos) s.erase(m + 2, 1);  // 1e-05 -> 1e-5
  return s;
}

std::vector<std::string> tick_labels(const std::vector<double>& values) {
  std::vector<std::string> labels;
  for (const double v : values) labels.push_back(short_number(v));
  bool alike = false;
  for (std::size_t i = 1; i < labels.size(); ++i) alike = alike || labels[i] == labels[i - 1];
  if (!alike) return labels;
  const double step = values[1] - values[0];
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  for (std::size_t i = 0; i < values.size(); ++i) {
    char text[48];
    std::snprintf(text, sizeof text, "%.*f", decimals, values[i]);
    labels[i] = text;
  }
  return labels;
}

}  // namespace setloc::cli
