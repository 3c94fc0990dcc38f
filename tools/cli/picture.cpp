#include "cli/picture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

#include "cli/locate_summary.hpp"
#include "cli/render.hpp"

namespace setloc::cli {
namespace {

constexpr double kMargin = 78.0;     // left of every panel column: tick labels, axis title
constexpr double kView = 340.0;      // the two top panels
constexpr double kPanel = 270.0;     // the subpaving panels
constexpr double kColumnGap = 92.0;  // between panels
constexpr double kTopY = 96.0;       // the top panels' upper edge
constexpr Colour kFinal = Colour::rgb8(20, 20, 20);
constexpr Colour kPath = Colour::rgb8(90, 90, 90);

std::string fixed(double v, int decimals) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void add(const Interval& x) { add(x.lo()), add(x.hi()); }
};

// Equal scales on both axes: the wider range sets the span of both, padded.
std::pair<Range, Range> square(Range u, Range v, double pad, double minimum) {
  if (!(u.hi >= u.lo)) u = {0.0, 1.0};
  if (!(v.hi >= v.lo)) v = {0.0, 1.0};
  const double w = std::max({u.hi - u.lo, v.hi - v.lo, minimum}) * (1.0 + pad);
  const double cu = 0.5 * (u.lo + u.hi), cv = 0.5 * (v.lo + v.hi);
  return {{cu - 0.5 * w, cu + 0.5 * w}, {cv - 0.5 * w, cv + 0.5 * w}};
}

// Whether a position box has finite x and y bounds (the many-beacon engine may leave a bound
// NaN on a candidate it could not enclose: such a box is not drawn).
bool drawable(const IVector3& box) {
  return std::isfinite(box[0].lo()) && std::isfinite(box[0].hi()) && std::isfinite(box[1].lo()) &&
         std::isfinite(box[1].hi());
}

// Where the vehicle was at a stop according to one candidate: its pose, else
// the centre of its position box.
std::array<double, 2> position_of(const Candidate& c) {
  if (c.world_T_vehicle)
    return {c.world_T_vehicle->translation().x(), c.world_T_vehicle->translation().y()};
  return {c.enclosure.position[0].mid(), c.enclosure.position[1].mid()};
}

// Each candidate left at the last stop traced back to stop 0 through its
// parents: path[s] is the candidate of that lineage at stop s.
std::vector<std::vector<const Candidate*>> lineages(const LocateResult& r) {
  std::vector<std::vector<const Candidate*>> out;
  if (r.stops.empty()) return out;
  for (const Candidate& last : r.stops.back().candidates) {
    std::vector<const Candidate*> path(r.stops.size(), nullptr);
    const Candidate* c = &last;
    for (std::size_t s = r.stops.size(); s-- > 0 && c;) {
      path[s] = c;
      const auto parent = static_cast<std::size_t>(c->parent);
      c = s > 0 && c->parent >= 0 && parent < r.stops[s - 1].candidates.size()
              ? &r.stops[s - 1].candidates[parent]
              : nullptr;
    }
    out.push_back(std::move(path));
  }
  return out;
}

// Beacon k filled when matched[k], else hollow; every beacon filled when `matched` is empty.
void draw_beacons(const Plot& p, const Scene& scene, const std::vector<bool>& matched) {
  for (std::size_t k = 0; k < scene.beacons.size(); ++k) {
    const auto& b = scene.beacons[k];
    if (matched.empty() || matched[k]) {
      p.square(b.x(), b.y(), 5.0, kBlack, {kNone, 0.0});
    } else {
      p.square(b.x(), b.y(), 4.3, kWhite, {kBlack, 1.4});
    }
    p.text(b.x(), b.y(), 8.0, -7.0, "B" + std::to_string(k),
           {12.0, kBlack, Anchor::kStart, Baseline::kAlphabetic, true});
  }
}

// The beacons some candidate left at the last stop matches (the final candidate's, when unique).
std::vector<bool> matched_beacons(const Scene& scene, const LocateResult& r) {
  std::vector<bool> out(scene.beacons.size(), false);
  if (r.stops.empty()) return out;
  for (const Candidate& c : r.stops.back().candidates) {
    for (std::size_t k = 0; k < c.matching.size() && k < out.size(); ++k) {
      if (c.matching[k] >= 0) out[k] = true;
    }
  }
  return out;
}

// From each lineage's pose at each stop, a line to every beacon it matched there, in the stop's
// colour: which beacons the stop's measurements were taken to be.
void draw_sight_lines(const Plot& p, const Scene& scene,
                      const std::vector<std::vector<const Candidate*>>& paths) {
  for (const auto& path : paths) {
    for (std::size_t s = 0; s < path.size(); ++s) {
      if (!path[s]) continue;
      const auto [u, v] = position_of(*path[s]);
      for (std::size_t k = 0; k < path[s]->matching.size() && k < scene.beacons.size(); ++k) {
        if (path[s]->matching[k] < 0) continue;
        p.polyline({{u, v}, {scene.beacons[k].x(), scene.beacons[k].y()}},
                   {palette(s).alpha(0.85), 1.2});
      }
    }
  }
}

void draw_final_pose(Figure& f, const Plot& p, const LocateResult& r) {
  const Candidate* c = r.unique_candidate();
  if (!c) return;
  const auto& box = c->enclosure.position;
  if (drawable(box))
    p.box(box[0].lo(), box[0].hi(), box[1].lo(), box[1].hi(), kNone, {kFinal, 1.6});
  const Pose& pose = *r.world_T_vehicle;
  const double yaw = pose.rpy_deg()[2] * std::numbers::pi / 180.0;
  const double x = p.X(pose.translation().x()), y = p.Y(pose.translation().y());
  f.arrow(x, y, x + 34.0 * std::cos(yaw), y - 34.0 * std::sin(yaw), {kFinal, 2.2}, 10.0);
  f.disc(x, y, 3.2, kFinal, {kWhite, 0.8});
}

// The path of every lineage, with a disc at each stop and, when `numbers`, the stop's number.
void draw_paths(const Plot& p, const std::vector<std::vector<const Candidate*>>& paths,
                bool numbers) {
  for (const auto& path : paths) {
    std::vector<std::array<double, 2>> points;
    for (const Candidate* c : path) {
      if (c) points.push_back(position_of(*c));
    }
    p.polyline(points, {kPath, 1.6, true});
    for (std::size_t s = 0; s < path.size(); ++s) {
      if (!path[s]) continue;
      const auto [u, v] = position_of(*path[s]);
      p.disc(u, v, 2.6, palette(s), {kBlack, 0.6});
      if (numbers) {
        p.text(u, v, -7.0, 4.0, std::to_string(s),
               {11.0, kBlack, Anchor::kEnd, Baseline::kHanging, true, false, kWhite.alpha(0.85)});
      }
    }
  }
}

void draw_position_boxes(const Plot& p, const LocateResult& r, double opacity) {
  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    for (const Candidate& c : r.stops[s].candidates) {
      const auto& box = c.enclosure.position;
      if (drawable(box)) {
        p.box(box[0].lo(), box[0].hi(), box[1].lo(), box[1].hi(), palette(s).alpha(opacity),
              {palette(s), 1.0});
      }
      const auto [u, v] = position_of(c);
      p.disc(u, v, 2.0, palette(s), {kNone, 0.0});
    }
  }
}

// The base triple a many-beacon stop row is drawn on: that of the candidate on the first
// lineage, else of the stop's first candidate.
std::array<int, 3> row_base(const StopResult& stop, const std::vector<const Candidate*>* lineage,
                            std::size_t index) {
  if (lineage && index < lineage->size() && (*lineage)[index])
    return (*lineage)[index]->base_beacons;
  return stop.candidates.empty() ? std::array<int, 3>{0, 1, 2} : stop.candidates[0].base_beacons;
}

// Beyond this many boxes in one panel they are drawn as pixels, not as rectangles: a vector
// picture of a million boxes took gigabytes of memory and half a minute.
constexpr std::size_t kMaxDrawnBoxes = 20'000;

// The boxes of `lists` (one per candidate, in its colour) on distances a and b as pixels, two per
// point of the panel: each box fills every pixel it touches, in its colour at the rectangles'
// opacity over white.
void draw_boxes_as_pixels(
    const Plot& p, const Range& su, const Range& sv,
    const std::vector<std::pair<std::size_t, const std::vector<DistanceBox>*>>& lists, int a,
    int b) {
  const int w = static_cast<int>(2.0 * p.area().w), h = static_cast<int>(2.0 * p.area().h);
  if (w <= 0 || h <= 0 || !(su.hi > su.lo) || !(sv.hi > sv.lo)) return;
  Raster image(w, h);
  const auto column = [&](double u) { return (u - su.lo) / (su.hi - su.lo) * w; };
  const auto row = [&](double v) { return (sv.hi - v) / (sv.hi - sv.lo) * h; };
  const auto clamp = [](double x, int n) {
    return static_cast<int>(std::clamp(std::floor(x), 0.0, static_cast<double>(n - 1)));
  };
  for (const auto& [ci, list] : lists) {
    const Colour c = palette(ci);
    const auto blend = [](double x) { return static_cast<std::uint8_t>(255.0 * (0.6 * x + 0.4)); };
    const std::uint8_t r = blend(c.r), g = blend(c.g), bl = blend(c.b);
    for (const DistanceBox& box : *list) {
      if (box[a].hi() < su.lo || box[a].lo() > su.hi || box[b].hi() < sv.lo || box[b].lo() > sv.hi)
        continue;
      const int x0 = clamp(column(box[a].lo()), w), x1 = clamp(column(box[a].hi()), w);
      const int y0 = clamp(row(box[b].hi()), h), y1 = clamp(row(box[b].lo()), h);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) image.set(x, y, r, g, bl);
    }
  }
  p.raster(image, su.lo, su.hi, sv.lo, sv.hi);
}

// One row of a stop: the subpaving on each pair of distances, coloured by candidate. With
// `base` (many beacons), the distances to those beacons: the boxes of the candidates paved on
// them, the hull of the others' distances to them dashed.
void draw_stop_row(Figure& f, const StopResult& stop, std::size_t index, double y0,
                   const std::array<int, 3>* base) {
  f.text(kMargin - 60.0, y0 - 30.0,
         base ? picture_base_heading(stop, index, *base) : picture_stop_heading(stop, index),
         {13.0, kBlack, Anchor::kStart, Baseline::kAlphabetic, true});
  const auto on_base = [&](const Candidate& c) { return !base || c.base_beacons == *base; };
  // The candidate's distance along the axis of the base's i-th beacon.
  const auto distance = [&](const Candidate& c, int i) {
    if (on_base(c)) return c.r_hull[i];
    const auto k = static_cast<std::size_t>((*base)[i]);
    return k < c.distances.size() ? c.distances[k] : Interval::empty();
  };
  const auto title = [&](int i) {
    return base ? "r(B" + std::to_string((*base)[i]) + ") (m)" : "r" + std::to_string(i) + " (m)";
  };
  static constexpr int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int q = 0; q < 3; ++q) {
    const int a = kPairs[q][0], b = kPairs[q][1];
    Range u, v;
    for (const Candidate& c : stop.candidates) u.add(distance(c, a)), v.add(distance(c, b));
    const auto [su, sv] = square(u, v, 0.12, 1.0);
    const Rect area{kMargin + q * (kPanel + kColumnGap), y0, kPanel, kPanel};
    const Plot p = f.plot(area, {su.lo, su.hi, title(a)}, {sv.lo, sv.hi, title(b)});
    std::size_t boxes = 0;
    std::vector<std::pair<std::size_t, const std::vector<DistanceBox>*>> lists;
    for (std::size_t ci = 0; ci < stop.candidates.size(); ++ci) {
      const Candidate& c = stop.candidates[ci];
      if (!on_base(c) || distance(c, a).is_empty() || distance(c, b).is_empty()) continue;
      boxes += c.box_list.size();
      lists.emplace_back(ci, &c.box_list);
    }
    const bool as_pixels = boxes > kMaxDrawnBoxes;
    if (as_pixels) draw_boxes_as_pixels(p, su, sv, lists, a, b);
    for (std::size_t ci = 0; ci < stop.candidates.size(); ++ci) {
      const Candidate& c = stop.candidates[ci];
      const Interval du = distance(c, a), dv = distance(c, b);
      if (du.is_empty() || dv.is_empty()) continue;
      if (on_base(c)) {
        if (as_pixels) {
          // The candidate's hull outlined: its boxes are pixels, under the rings.
          p.box(du.lo(), du.hi(), dv.lo(), dv.hi(), kNone, {palette(ci), 0.8});
        }
        static const std::vector<DistanceBox> kNoBoxes;
        for (const DistanceBox& box : as_pixels ? kNoBoxes : c.box_list) {
          p.box(box[a].lo(), box[a].hi(), box[b].lo(), box[b].hi(), palette(ci).alpha(0.6),
                {palette(ci), 0.3});
        }
      } else {
        p.box(du.lo(), du.hi(), dv.lo(), dv.hi(), kNone, {palette(ci), 1.0, true});
      }
      // A ring and the candidate's number, so that millimetre-sized components show.
      const double cu = du.mid(), cv = dv.mid();
      p.disc(cu, cv, 6.5, kNone, {palette(ci), 1.3});
      p.text(
          cu, cv, 9.0, 0.0, std::to_string(ci),
          {10.0, palette(ci), Anchor::kStart, Baseline::kCentral, true, false, kWhite.alpha(0.85)});
    }
    p.frame();
  }
}

}  // namespace

std::string picture_status(const LocateResult& r) {
  const std::size_t stops = r.stops.size();
  const std::string moves = count_of(stops > 0 ? stops - 1 : 0, "move");
  switch (r.status) {
    case LocateStatus::kUnique:
      return "unique: one candidate left at stop " + std::to_string(r.pose_stop) + " (" +
             count_of(stops, "stop") + ", " + moves + ")";
    case LocateStatus::kAmbiguous:
      return "ambiguous: " + count_of(r.stops.back().candidates.size(), "candidate") +
             " left after " + count_of(stops, "stop");
    case LocateStatus::kEmpty:
      return "empty: no pose is consistent with the measurements within their bounds";
    case LocateStatus::kIncomplete:
      return "incomplete: a limit was hit after " + count_of(stops, "stop");
  }
  return "";
}

std::string picture_stop_heading(const StopResult& stop, std::size_t index) {
  return "Stop " + std::to_string(index) + ": " + count_of(stop.candidates.size(), "candidate") +
         " from " + count_of(stop.boxes, "box", "boxes") +
         " (the subpaving on each pair of distances; colours are this stop's candidates)";
}

std::string picture_base_heading(const StopResult& stop, std::size_t index,
                                 const std::array<int, 3>& base) {
  std::string beacons;
  for (int i = 0; i < 3; ++i) beacons += (i == 0 ? "B" : ", B") + std::to_string(base[i]);
  return "Stop " + std::to_string(index) + ": " + count_of(stop.candidates.size(), "candidate") +
         " from " + count_of(stop.boxes, "box", "boxes") + "; distances to " + beacons +
         " (boxes: candidates paved on them; dashed: hulls of the others)";
}

std::string picture_beacons_legend(std::size_t n) {
  std::string names;
  if (n <= 4) {
    for (std::size_t k = 0; k < n; ++k) names += (k == 0 ? "B" : ", B") + std::to_string(k);
  } else {
    names = "B0 to B" + std::to_string(n - 1);
  }
  return "beacons " + names + " (world x, y)";
}

std::string picture_stop_legend(const StopResult& stop, std::size_t index) {
  const std::size_t n = stop.candidates.size();
  return "stop " + std::to_string(index) + ": " + count_of(n, "candidate") + ", position " +
         (n == 1 ? "box" : "boxes");
}

void render_locate_picture(const std::string& path, FigureFormat format, const Scene& scene,
                           const LocateResult& r) {
  const auto paths = lineages(r);
  const bool many = !scene.is_three_beacon();
  const std::vector<bool> matched = many ? matched_beacons(scene, r) : std::vector<bool>{};

  std::vector<LegendEntry> legend = {
      {Swatch::kSquare, kBlack, picture_beacons_legend(scene.beacons.size())}};
  if (many) {
    const bool one = r.unique_candidate() != nullptr;
    legend[0].label += one ? ", matched by the final candidate" : ", matched by a candidate left";
    legend.push_back({Swatch::kHollowSquare, kBlack,
                      one ? "beacons it leaves unmatched (unseen)"
                          : "beacons no candidate left matches (unseen)"});
    if (!paths.empty()) {
      legend.push_back({Swatch::kLine, kPath.alpha(0.85),
                        "sight lines: pose to each beacon matched, in its stop's colour"});
    }
  }
  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    // A stop without candidates has no box to show: its row says so.
    if (r.stops[s].candidates.empty()) continue;
    legend.push_back({Swatch::kBox, palette(s), picture_stop_legend(r.stops[s], s)});
  }
  if (!paths.empty()) {
    legend.push_back({Swatch::kLine, kPath,
                      paths.size() == 1
                          ? "path over the stops (odometry moves)"
                          : "paths of the " + count_of(paths.size(), "candidate") + " left"});
  }
  if (r.world_T_vehicle) {
    legend.push_back({Swatch::kArrow, kFinal,
                      "final pose at stop " + std::to_string(r.pose_stop) + ", heading"});
    legend.push_back({Swatch::kFrame, kFinal, "its guaranteed position box"});
  }

  const double rows_top = kTopY + kView + 110.0;
  const double row_height = kPanel + 110.0;
  Figure probe(1.0, 1.0);
  const double legend_x = kMargin + 2 * kView + kColumnGap + 28.0;
  const double width = std::max(
      {legend_x + probe.legend_width(legend) + 16.0, kMargin + 3 * kPanel + 2 * kColumnGap + 16.0});
  Figure f(std::ceil(width), std::ceil(rows_top + r.stops.size() * row_height));

  f.title("setloc locate: " + picture_status(r), 0.5 * f.width(), 14.0);
  std::string second;
  if (r.world_T_vehicle) {
    const Eigen::Vector3d& t = r.world_T_vehicle->translation();
    second = "pose at stop " + std::to_string(r.pose_stop) + ": x " + fixed(t.x(), 3) + " m, y " +
             fixed(t.y(), 3) + " m, z " + fixed(t.z(), 3) + " m, yaw " +
             fixed(r.world_T_vehicle->rpy_deg()[2], 2) + "\u00b0";
  } else {
    second = r.message.empty() ? "no pose" : r.message;
  }
  f.text(0.5 * f.width(), 48.0, second, {13.0, kBlack, Anchor::kMiddle, Baseline::kHanging});

  // Top view: the beacons, every candidate's position box, the path and the final pose.
  Range u, v;
  for (const auto& b : scene.beacons) u.add(b.x()), v.add(b.y());
  for (const StopResult& s : r.stops) {
    for (const Candidate& c : s.candidates)
      u.add(c.enclosure.position[0]), v.add(c.enclosure.position[1]);
  }
  {
    const auto [su, sv] = square(u, v, 0.15, 1.0);
    const Plot p =
        f.plot({kMargin, kTopY, kView, kView}, {su.lo, su.hi, "x (m)"}, {sv.lo, sv.hi, "y (m)"});
    f.text(kMargin, kTopY - 10.0, "Top view",
           {13.0, kBlack, Anchor::kStart, Baseline::kAlphabetic, true});
    draw_position_boxes(p, r, 0.25);
    if (many) draw_sight_lines(p, scene, paths);
    draw_paths(p, paths, false);
    draw_beacons(p, scene, matched);
    draw_final_pose(f, p, r);
    p.frame();
  }

  // Close-up: the lineages' boxes, path with stop numbers, the final pose.
  Range cu, cv;
  for (const auto& path : paths) {
    for (const Candidate* c : path) {
      if (c) cu.add(c->enclosure.position[0]), cv.add(c->enclosure.position[1]);
    }
  }
  const double close_x = kMargin + kView + kColumnGap;
  f.text(close_x, kTopY - 10.0, "Close-up of the path, stop numbers",
         {13.0, kBlack, Anchor::kStart, Baseline::kAlphabetic, true});
  if (paths.empty()) {
    f.rect({close_x, kTopY, kView, kView}, kNone, {});
    f.text(close_x + 0.5 * kView, kTopY + 0.5 * kView, "no candidate left",
           {13.0, kBlack, Anchor::kMiddle, Baseline::kCentral});
  } else {
    const auto [su, sv] = square(cu, cv, 0.3, 1.0);
    const Plot p =
        f.plot({close_x, kTopY, kView, kView}, {su.lo, su.hi, "x (m)"}, {sv.lo, sv.hi, "y (m)"});
    for (const auto& path : paths) {
      for (std::size_t s = 0; s < path.size(); ++s) {
        if (!path[s] || !drawable(path[s]->enclosure.position)) continue;
        const auto& box = path[s]->enclosure.position;
        p.box(box[0].lo(), box[0].hi(), box[1].lo(), box[1].hi(), palette(s).alpha(0.2),
              {palette(s), 1.0});
      }
    }
    draw_paths(p, paths, true);
    draw_final_pose(f, p, r);
    p.frame();
  }
  f.legend(legend_x, kTopY, legend);

  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    const std::array<int, 3> base = row_base(r.stops[s], paths.empty() ? nullptr : &paths[0], s);
    draw_stop_row(f, r.stops[s], s, rows_top + s * row_height, many ? &base : nullptr);
  }
  f.write(path, format);
}

}  // namespace setloc::cli
