// Every figure type through the real command, read back: the page has its
// size, text was drawn (dark pixels in the title band; glyphs in an SVG), and
// the data region holds the data where it should (a map's singular line, the
// bars, the points, the boxes and path of a run). Captions count with plurals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/picture.hpp"
#include "figure_files.hpp"
#include "run_command.hpp"

namespace setloc::testing {
namespace {

const std::string kScene = std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_scene.json";

Pixels png_of(const std::string& path) {
  std::string error;
  const auto image = read_png(path, &error);
  EXPECT_TRUE(image.has_value()) << path << ": " << error;
  return image.value_or(Pixels{});
}

void expect_title_drawn(const Pixels& p, int top, int bottom) {
  EXPECT_GT(p.count(p.width / 2 - 200, top, p.width / 2 + 200, bottom, dark), 60)
      << "dark text pixels in the title band";
}

// Two beacons on y = 50 in [0, 100]^2: the range GDOP is singular on their
// baseline and near 1 on the circle with the baseline as diameter.
const std::string kGdop =
    "gdop --beacons 35,50,65,50 --model range --region 0,0,100,100 --size 480,480 --out ";

TEST(Figures, AGdopMapHasItsSizeATitleAndTheSingularLineWhereTheBeaconsAre) {
  const std::string png = scratch_path("map.png");
  ASSERT_EQ(run_setloc(kGdop + png).exit_code, 0);
  const Pixels p = png_of(png);
  // 480 map pixels, 78 left for the y labels, 28 + 22 + 76 for the colour bar;
  // 58 above for the title, 62 + 2 notes of 17 + 8 below.
  EXPECT_EQ(p.width, 684);
  EXPECT_EQ(p.height, 642);
  EXPECT_EQ(p.channels, 3);
  expect_title_drawn(p, 8, 34);
  const int x0 = 78, y0 = 58, side = 480;
  EXPECT_GT(p.count(x0, y0, x0 + side, y0 + side, not_white), side * side * 95 / 100)
      << "the colour map fills its area";
  const auto page = [&](double x, double y) {
    return p.at(x0 + static_cast<int>(x / 100 * side),
                y0 + static_cast<int>((100 - y) / 100 * side));
  };
  EXPECT_TRUE(dark(page(50, 50))) << "singular between the beacons";
  EXPECT_FALSE(dark(page(50, 70))) << "good geometry off the baseline";
  const auto bar_top = p.at(600, y0 + 3), bar_bottom = p.at(600, y0 + side - 3);
  EXPECT_TRUE(dark(bar_top)) << "the colour bar's dark end is at the top";
  EXPECT_GT(bar_bottom[0] + bar_bottom[1], 400) << "and its pale end at the bottom";
  EXPECT_GT(p.count(610, y0, 684, y0 + side, dark), 40) << "the colour bar's tick labels";
  EXPECT_EQ(p.count(620, 560, 684, 642, not_white), 0) << "the corner is background";
}

TEST(Figures, AGdopMapIsWrittenAsSvgOrPdfByItsName) {
  const std::string svg = scratch_path("map.svg"), pdf = scratch_path("map.pdf");
  ASSERT_EQ(run_setloc(kGdop + svg).exit_code, 0);
  ASSERT_EQ(run_setloc(kGdop + pdf).exit_code, 0);
  const std::string text = read_file(svg);
  const auto page = read_svg_page(text);
  ASSERT_TRUE(page.has_value()) << text.substr(0, 300);
  EXPECT_EQ(page->width, 684);
  EXPECT_EQ(page->height, 642);
  EXPECT_EQ(page->view_box, "0 0 684 642");
  EXPECT_GT(page->glyph_symbols, 10) << "text was drawn";
  EXPECT_GT(page->glyphs_used, 60);
  EXPECT_NE(text.find("<image"), std::string::npos) << "the map raster";
  EXPECT_EQ(read_file(pdf).substr(0, 5), "%PDF-");
}

TEST(Figures, AnErrorMapIsGreyWithItsSizeATitleAndDarkPixelsNearTheBeaconCircle) {
  const std::string dir = scratch_path("maps");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(run_setloc("simulate2d --out " + dir + " --step 2").exit_code, 0);
  const Pixels p = png_of(dir + "/noncollinear-ccw-position.png");
  // 51 points a side, enlarged 10 times to 510.
  EXPECT_EQ(p.width, 78 + 510 + 28 + 22 + 76);
  EXPECT_EQ(p.height, 58 + 510 + 62 + 2 * 17 + 8);
  EXPECT_EQ(p.channels, 1);
  expect_title_drawn(p, 8, 34);
  const int x0 = 78, y0 = 58, side = 510;
  const int area = side * side;
  EXPECT_GT(p.count(x0, y0, x0 + side, y0 + side, dark), area / 200) << "large errors";
  EXPECT_GT(p.count(x0, y0, x0 + side, y0 + side, near_colour(255, 255, 255, 8)), area / 3)
      << "small errors";
  // The centre of the beacons' circle, (50, 40.6), is far from it: small errors.
  const auto centre = p.at(x0 + static_cast<int>(51.0 / 102 * side),
                           y0 + static_cast<int>((102 - 41.6) / 102 * side));
  EXPECT_GT(centre[0], 200) << "pale inside the circle";
}

TEST(Figures, TheStudyChartsHaveTheirSizeATitleBarsAndPoints) {
  const std::string dir = scratch_path("study");
  ASSERT_EQ(run_setloc("study3d --out " + dir + " --scenes 24 --stops 3 --seed 9").exit_code, 0);
  for (const char* name : {"candidates.png", "stops.png", "error_vs_gdop.png"}) {
    const Pixels p = png_of(dir + "/" + name);
    EXPECT_EQ(p.width, 640) << name;
    EXPECT_EQ(p.height, 420) << name;
    expect_title_drawn(p, 6, 30);
    EXPECT_GT(p.count(0, 360, 640, 420, dark), 60) << name << ": tick labels and the axis title";
  }
  const int ax0 = 78, ay0 = 46, ax1 = 618, ay1 = 352;
  EXPECT_GT(png_of(dir + "/candidates.png").count(ax0, ay0, ax1, ay1, near_colour(31, 119, 180)),
            2000)
      << "bars";
  EXPECT_GT(
      png_of(dir + "/error_vs_gdop.png").count(ax0, ay0, ax1, ay1, near_colour(225, 104, 104, 30)),
      20)
      << "points";
}

// The example: 6 candidates at stop 0, 1 after a one-metre move; two rows of subpavings.
// A picture that cannot be written exits 2 with its reason, but the result is not lost: the JSON
// still goes to standard output or to --output (an empty file was left there before).
TEST(Figures, APictureThatCannotBeWrittenLosesNoResult) {
  const std::string dir = scratch_path("a_directory");
  std::filesystem::create_directories(dir);
  const std::string out = scratch_path("result.json");
  auto r = run_setloc("locate --threads 1 --picture " + dir + " --output " + out + " " + kScene);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir + ": cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(out))["status"], "unique");
  r = run_setloc("locate --threads 1 --json --picture " + dir + " " + kScene);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "unique");
}

// A picture the disk cannot hold names the system's reason in every format (cairo's own words
// for SVG and PDF, "error while writing to output stream", and libpng's "Write Error" named none),
// and the result stands.
TEST(Figures, APictureTheDiskCannotHoldNamesTheReason) {
  for (const char* ext : {"svg", "pdf", "png"}) {
    const std::string path = scratch_path(std::string("full.") + ext);
    std::filesystem::remove(path);
    std::filesystem::create_symlink("/dev/full", path);
    const auto r = run_setloc("locate --threads 1 --json --picture " + path + " " + kScene);
    EXPECT_EQ(r.exit_code, 2) << ext << ": " << r.err;
    EXPECT_NE(r.err.find(path + ": cannot write: No space left on device"), std::string::npos)
        << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "unique") << ext;
  }
}

// A PNG taller than cairo's 32767 pixels (85 stops and more, 380 a stop row) crashed the command
// (a null image); it is now a picture that cannot be written, and the result stands.
TEST(Figures, APngTooTallForARasterIsRefusedAndTheResultStands) {
  nlohmann::json scene = nlohmann::json::parse(
      read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_stop0.json"));
  const nlohmann::json stop = scene["stops"][0];
  for (int i = 1; i < 85; ++i) {
    nlohmann::json next = stop;
    next["odometry"] = 0.0;  // standing still: the same directions fit at every stop
    scene["stops"].push_back(next);
  }
  const std::string path = scratch_path("standing.json"), png = scratch_path("tall.png");
  write_file(path, scene.dump());
  const auto r = run_setloc("locate --threads 1 --all-stops --json --picture " + png + " " + path);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(png + ": cannot write the PNG: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than the 32767 a side a raster image may have; write it as .svg or "
                       ".pdf"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["stops"].size(), 85u);
}

// A paving of hundreds of thousands of boxes is drawn as pixels: the SVG stays small (a vector
// drawing of a million boxes was 335 MB and took 3.8 GB of memory).
TEST(Figures, APictureOfHundredsOfThousandsOfBoxesStaysSmall) {
  nlohmann::json scene = nlohmann::json::parse(
      read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_stop0.json"));
  scene["angle_error_arcsec"] = {{"azimuth", 36000}, {"elevation", 36000}};
  const std::string path = scratch_path("wide.json"), svg = scratch_path("wide.svg");
  write_file(path, scene.dump());
  const auto r =
      run_setloc("locate --threads 1 --epsilon 0.02 --json --picture " + svg + " " + path);
  ASSERT_EQ(r.exit_code, 3) << r.err;  // the box limit
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_GT(out["stats"]["boxes_evaluated"].get<double>(), 500'000.0);
  const std::string drawn = read_file(svg);
  EXPECT_LT(drawn.size(), 2'000'000u);
  EXPECT_NE(drawn.find("<image"), std::string::npos) << "the boxes as pixels";
}

TEST(Figures, TheLocatePictureHasItsSizeATitleTheBeaconsThePathAndTheBoxes) {
  const std::string png = scratch_path("run.png");
  ASSERT_EQ(run_setloc("locate --json --picture " + png + " " + kScene).exit_code, 0);
  const Pixels p = png_of(png);
  // 96 above the top views of 340, 110 under them, 380 a stop row.
  EXPECT_EQ(p.height, 96 + 340 + 110 + 2 * 380);
  EXPECT_GE(p.width, 78 + 3 * 270 + 2 * 92);
  EXPECT_EQ(p.channels, 3);
  expect_title_drawn(p, 8, 32);
  const int top = 96, view = 340, top_x = 78, close_x = 78 + 340 + 92;
  EXPECT_GT(p.count(top_x, top, top_x + view, top + view, dark), 250) << "beacons, final pose";
  EXPECT_GT(p.count(close_x, top, close_x + view, top + view, near_colour(31, 119, 180, 40)), 30)
      << "stop 0's box on the path";
  EXPECT_GT(p.count(close_x, top, close_x + view, top + view, near_colour(90, 90, 90, 20)), 20)
      << "the path from stop 0 to stop 1";
  EXPECT_GT(p.count(close_x, top, close_x + view, top + view, dark), 60) << "arrow, stop numbers";
  EXPECT_GT(p.count(close_x + view + 20, top, p.width, top + 150, dark), 300) << "the legend";
  const int row1 = 96 + 340 + 110 + 380;
  EXPECT_GT(p.count(78, row1, 78 + 270, row1 + 270, near_colour(111, 164, 210, 25)), 200)
      << "stop 1's boxes on (r0, r1)";
}

TEST(Figures, TheLocatePictureIsSvgUnlessItsNameSaysPngOrPdf) {
  const std::string svg = scratch_path("run.svg"), plain = scratch_path("run"),
                    pdf = scratch_path("run.pdf");
  for (const std::string& path : {svg, plain, pdf}) {
    ASSERT_EQ(run_setloc("locate --json --picture " + path + " " + kScene).exit_code, 0) << path;
  }
  const auto page = read_svg_page(read_file(svg));
  ASSERT_TRUE(page.has_value());
  EXPECT_EQ(page->height, 96 + 340 + 110 + 2 * 380);
  EXPECT_GT(page->glyphs_used, 300) << "titles, tick labels, legend, stop numbers";
  EXPECT_TRUE(read_svg_page(read_file(plain)).has_value()) << "no known ending: SVG";
  EXPECT_EQ(read_file(pdf).substr(0, 5), "%PDF-");
}

// The eight-beacon site: unique after one move. In the top view every beacon is a square at its
// place, filled when the final candidate matched it, hollow else; a line in a stop's colour runs
// from the pose to each matched beacon and to no other; the stop rows show the boxes.
TEST(Figures, TheManyBeaconPictureMarksTheMatchedBeaconsAndDrawsTheSightLines) {
  const std::string png = scratch_path("site8.png");
  const auto run = run_setloc("locate --json --picture " + png + " " +
                              std::string(SETLOC_SOURCE_DIR) + "/examples/site8_scene.json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = nlohmann::json::parse(run.out);
  const nlohmann::json scene = nlohmann::json::parse(
      read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/site8_scene.json"));
  ASSERT_EQ(out["status"], "unique");
  const Pixels p = png_of(png);
  EXPECT_EQ(p.height, 96 + 340 + 110 + static_cast<int>(out["stops"].size()) * 380);
  expect_title_drawn(p, 8, 32);

  // The top view's scale, as picture.cpp sets it: the beacons and every position box, the wider
  // side padded by 15 %, the same scale on both axes.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  const auto add = [&](int axis, double v) {
    if (std::isfinite(v)) lo[axis] = std::min(lo[axis], v), hi[axis] = std::max(hi[axis], v);
  };
  for (const auto& b : scene["beacons"]) add(0, b[0]), add(1, b[1]);
  for (const auto& stop : out["stops"]) {
    for (const auto& c : stop["candidates"]) {
      for (int axis = 0; axis < 2; ++axis) {
        const auto& side = c["position_box"][axis];
        if (side[0].is_number() && side[1].is_number()) add(axis, side[0]), add(axis, side[1]);
      }
    }
  }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1.0}) * 1.15;
  const double u0 = 0.5 * (lo[0] + hi[0]) - 0.5 * span, v0 = 0.5 * (lo[1] + hi[1]) - 0.5 * span;
  const auto page_x = [&](double u) { return 78.0 + (u - u0) / span * 340.0; };
  const auto page_y = [&](double v) { return 96.0 + 340.0 - (v - v0) / span * 340.0; };
  const auto coloured = [](const std::array<int, 3>& c) {
    return std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}) > 50;
  };

  const nlohmann::json& pose = out["pose"];
  const double px = page_x(pose["position"][0]), py = page_y(pose["position"][1]);
  std::vector<std::array<double, 2>> matched_at;  // page positions of the matched beacons
  for (std::size_t k = 0; k < scene["beacons"].size(); ++k) {
    const double bx = page_x(scene["beacons"][k][0]), by = page_y(scene["beacons"][k][1]);
    const int x = static_cast<int>(std::lround(bx)), y = static_cast<int>(std::lround(by));
    const int ring =
        p.count(x - 5, y - 5, x + 6, y + 6, dark) - p.count(x - 2, y - 2, x + 3, y + 3, dark);
    EXPECT_GT(ring, 12) << "beacon " << k << ": its square";
    const bool is_matched = pose["association"][k].get<int>() >= 0;
    if (is_matched) matched_at.push_back({bx, by});
    EXPECT_EQ(p.count(x - 1, y - 1, x + 2, y + 2, dark), is_matched ? 9 : 0)
        << "beacon " << k << (is_matched ? ": filled, matched" : ": hollow, unmatched");
  }
  EXPECT_EQ(matched_at.size(), 4u) << "four beacons measured at each stop";
  // Page distance from (x, y) to the segment from the pose to b.
  const auto off_line = [&](double x, double y, const std::array<double, 2>& b) {
    const double dx = b[0] - px, dy = b[1] - py;
    const double t = std::clamp(((x - px) * dx + (y - py) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    return std::hypot(x - px - t * dx, y - py - t * dy);
  };
  // From the pose to each beacon, seven points: on a stop's line when the beacon was matched;
  // uncoloured when not, wherever no matched beacon's line passes within 3 units.
  int away = 0;
  for (std::size_t k = 0; k < scene["beacons"].size(); ++k) {
    const double bx = page_x(scene["beacons"][k][0]), by = page_y(scene["beacons"][k][1]);
    const bool is_matched = pose["association"][k].get<int>() >= 0;
    for (int i = 2; i <= 8; ++i) {
      const double x = px + 0.1 * i * (bx - px), y = py + 0.1 * i * (by - py);
      const int ix = static_cast<int>(std::lround(x)), iy = static_cast<int>(std::lround(y));
      const bool colour = p.count(ix - 1, iy - 1, ix + 2, iy + 2, coloured) > 0;
      if (is_matched) {
        EXPECT_TRUE(colour) << "beacon " << k << ": its line, point " << i;
        continue;
      }
      if (std::all_of(matched_at.begin(), matched_at.end(),
                      [&](const auto& b) { return off_line(x, y, b) > 3.0; })) {
        ++away;
        EXPECT_FALSE(colour) << "beacon " << k << ": no line, point " << i;
      }
    }
  }
  EXPECT_GT(away, 15) << "points checked towards the unmatched beacons";
  const int last_row = 96 + 340 + 110 + (static_cast<int>(out["stops"].size()) - 1) * 380;
  EXPECT_GT(p.count(78, last_row, 78 + 270, last_row + 270, near_colour(111, 164, 210, 25)), 20)
      << "the last stop's boxes on the distances to its base beacons";
}

TEST(Figures, TheLocateLegendNamesEveryBeacon) {
  EXPECT_EQ(cli::picture_beacons_legend(3), "beacons B0, B1, B2 (world x, y)");
  EXPECT_EQ(cli::picture_beacons_legend(4), "beacons B0, B1, B2, B3 (world x, y)");
  EXPECT_EQ(cli::picture_beacons_legend(8), "beacons B0 to B7 (world x, y)");
  EXPECT_EQ(cli::picture_beacons_legend(32), "beacons B0 to B31 (world x, y)");
  StopResult stop;
  stop.boxes = 21;
  stop.candidates.resize(2);
  EXPECT_EQ(cli::picture_base_heading(stop, 0, {2, 5, 6}).substr(0, 67),
            "Stop 0: 2 candidates from 21 boxes; distances to B2, B5, B6 (boxes:");
}

TEST(Figures, TickLabelsKeepTheirDigitsUnlessNeighboursWouldReadAlike) {
  using V = std::vector<std::string>;
  EXPECT_EQ(cli::tick_labels({0.0, 20.0, 40.0}), (V{"0", "20", "40"}));
  EXPECT_EQ(cli::tick_labels({36.0, 36.2, 36.4}), (V{"36", "36.2", "36.4"}));
  EXPECT_EQ(cli::tick_labels({117.8, 118.0, 118.2, 118.4}),
            (V{"117.8", "118.0", "118.2", "118.4"}));
  EXPECT_EQ(cli::tick_labels({99.99, 100.0, 100.01}), (V{"99.99", "100.00", "100.01"}));
  EXPECT_EQ(cli::tick_labels({1000.0, 1000.5, 1001.0}), (V{"1000.0", "1000.5", "1001.0"}));
}

TEST(Figures, TheLocateCaptionsCountWithPlurals) {
  StopResult one, two;
  one.boxes = 1;
  one.candidates.resize(1);
  two.boxes = 7;
  two.candidates.resize(2);
  EXPECT_EQ(cli::picture_stop_heading(one, 1).substr(0, 30), "Stop 1: 1 candidate from 1 box");
  EXPECT_EQ(cli::picture_stop_heading(two, 0).substr(0, 33), "Stop 0: 2 candidates from 7 boxes");
  EXPECT_EQ(cli::picture_stop_legend(one, 1), "stop 1: 1 candidate, position box");
  EXPECT_EQ(cli::picture_stop_legend(two, 0), "stop 0: 2 candidates, position boxes");
  LocateResult r;
  r.status = LocateStatus::kUnique;
  r.pose_stop = 0;
  r.stops = {one};
  EXPECT_EQ(cli::picture_status(r), "unique: one candidate left at stop 0 (1 stop, 0 moves)");
  r.pose_stop = 1;
  r.stops = {two, one};
  EXPECT_EQ(cli::picture_status(r), "unique: one candidate left at stop 1 (2 stops, 1 move)");
  r.status = LocateStatus::kAmbiguous;
  r.stops = {two, two};
  EXPECT_EQ(cli::picture_status(r), "ambiguous: 2 candidates left after 2 stops");
}

}  // namespace
}  // namespace setloc::testing
