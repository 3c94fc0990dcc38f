// `setloc gdop` through the real command: a PNG per model, the default region
// and size, the summary row against Kelly's closed forms, argument errors.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "cli/gdop_map.hpp"
#include "figure_files.hpp"
#include "run_command.hpp"

namespace setloc::testing {
namespace {

std::map<std::string, std::string> summary_of(const std::string& out) {
  const auto lines = lines_of(out);
  std::map<std::string, std::string> row;
  if (lines.size() != 2) return row;
  std::stringstream h(lines[0]), v(lines[1]);
  std::string name, value;
  while (std::getline(h, name, ',') && std::getline(v, value, ',')) row[name] = value;
  return row;
}

double number(const std::map<std::string, std::string>& row, const std::string& key) {
  const auto it = row.find(key);
  return it == row.end() ? std::nan("") : std::stod(it->second);
}

// Runs `setloc gdop ARGS --out PNG` and returns its summary row (empty after a failure, so that
// row.at() then throws and number() is NaN).
std::map<std::string, std::string> gdop_summary(const std::string& args, const std::string& png) {
  const auto r = run_setloc("gdop " + args + " --out " + png);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0 ? summary_of(r.out) : std::map<std::string, std::string>{};
}

TEST(GdopCli, EveryModelWritesAColourMapAndASummaryRow) {
  for (const char* model : {"range", "bearing", "triangulation"}) {
    const std::string png = scratch_path(std::string(model) + ".png");
    const auto row = gdop_summary("--beacons 20,20,80,30,50,80 --model " + std::string(model), png);
    ASSERT_FALSE(row.empty()) << model;
    std::string error;
    const auto image = read_png(png, &error);
    ASSERT_TRUE(image.has_value()) << model << ": " << error;
    EXPECT_EQ(image->channels, 3) << model;
    EXPECT_GT(image->width, 800) << model;
    EXPECT_GT(image->height, 800) << model;
    EXPECT_EQ(row.at("model"), model);
    EXPECT_EQ(row.at("width"), "800");
    EXPECT_EQ(row.at("height"), "800");
    EXPECT_LE(number(row, "min"), number(row, "median"));
    EXPECT_LE(number(row, "median"), number(row, "max"));
  }
}

TEST(GdopCli, TheDefaultRegionIsTheBeaconBoxEnlargedByHalf) {
  const std::string png = scratch_path("map.png");
  const auto row = gdop_summary("--beacons 0,0,10,0,5,8 --model triangulation", png);
  // Box [0, 10] x [0, 8], 15 x 12 about its centre (5, 4); 800 pixels on the long side.
  EXPECT_DOUBLE_EQ(number(row, "x0"), -2.5);
  EXPECT_DOUBLE_EQ(number(row, "y0"), -2.0);
  EXPECT_DOUBLE_EQ(number(row, "x1"), 12.5);
  EXPECT_DOUBLE_EQ(number(row, "y1"), 10.0);
  EXPECT_EQ(row.at("width"), "800");
  EXPECT_EQ(row.at("height"), "640");
  EXPECT_EQ(row.at("quantity"), "gdop") << "the map is the GDOP for every model by default";
}

TEST(GdopCli, SizeIsTheSampleGridAndTheImageDrawsEachSampleAsASquareOfPixels) {
  const std::string png = scratch_path("map.png");
  const auto row = gdop_summary(
      "--beacons 0,0,30,0,15,20 --model triangulation --quantity position "
      "--size 200,150",
      png);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.at("width"), "200");
  EXPECT_EQ(row.at("height"), "150");
  std::string error;
  const auto image = read_png(png, &error);
  ASSERT_TRUE(image.has_value()) << error;
  // 200 x 150 samples at 3 x 3 pixels (600 >= 480 on the long side), with the margins around.
  EXPECT_GT(image->width, 600);
  EXPECT_GT(image->height, 450);
  EXPECT_LT(image->width, 600 + 400);
  const auto help = run_setloc("gdop --help");
  EXPECT_NE(help.out.find("the map's sample grid"), std::string::npos) << help.out;
}

TEST(GdopCli, RangeGdopIsAtLeastOneAndReachesOneOnThalesCircle) {
  // 1/|sin theta| >= 1, with equality where the lines of sight are perpendicular:
  // the circle on the baseline as diameter crosses the region.
  const std::string png = scratch_path("range.png");
  const auto row =
      gdop_summary("--beacons -1,0,1,0 --model range --region -2,-2,2,2 --size 401,401", png);
  EXPECT_GE(number(row, "min"), 1.0 - 1e-12);
  EXPECT_LT(number(row, "min"), 1.0 + 1e-3);
  EXPECT_GT(number(row, "max"), 100.0) << "near the baseline";
}

TEST(GdopCli, EveryPixelOnTheLineThroughTwoBeaconsIsSingular) {
  // Pixel centres (+-0.5, 0) between the beacons and (+-1.5, 0) beyond them, on their line:
  // the lines of sight are parallel there, and no fix is determined.
  for (const char* model : {"range", "bearing"}) {
    const auto row = gdop_summary(
        "--beacons -1,0,1,0 --region -2,-1.5,2,1.5 --size 4,3 --model " + std::string(model),
        scratch_path("line.png"));
    EXPECT_EQ(row.at("singular_pixels"), "4") << model;
    EXPECT_LT(number(row, "max"), 100.0) << model << ": the other rows are not near-singular";
  }
  // Three collinear beacons: the line through them is singular for the triangulation too.
  const auto row = gdop_summary(
      "--beacons -1,0,0.5,0,3,0 --region -4,-1.5,4,1.5 --size 8,3 --model triangulation",
      scratch_path("line3.png"));
  EXPECT_EQ(row.at("singular_pixels"), "8");
}

TEST(GdopCli, BearingGdopAtAKnownPointMatchesTheRangeProduct) {
  // One pixel, centred on (0, 0): beacons (2, 0), (0, 3) at a right angle, GDOP = 6.
  const auto row =
      gdop_summary("--beacons 2,0,0,3 --model bearing --region -0.5,-0.5,0.5,0.5 --size 2,2",
                   scratch_path("b.png"));
  // The four pixel centres (+-0.25, +-0.25) bracket the value 6 at the origin.
  EXPECT_LT(number(row, "min"), 6.0);
  EXPECT_GT(number(row, "max"), 6.0);
  EXPECT_NEAR(number(row, "median"), 6.0, 1.5);
}

TEST(GdopCli, SizeResolutionQuantityAndSigmaAreHonoured) {
  const std::string png = scratch_path("t.png");
  const std::string heading =
      "--beacons 0,0,10,0,5,8 --model triangulation --region 0,0,10,5 --resolution 0.1 "
      "--quantity heading ";
  auto row = gdop_summary(heading + "--sigma-deg 0.5", png);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.at("width"), "100");
  EXPECT_EQ(row.at("height"), "50");
  EXPECT_EQ(row.at("quantity"), "heading");
  const double heading_half = number(row, "median");
  row = gdop_summary(heading + "--sigma-deg 1", png);
  EXPECT_NEAR(number(row, "median"), 2.0 * heading_half, 1e-6 * heading_half)
      << "the standard deviation is linear in sigma";
  row = gdop_summary("--beacons 0,0,10,0,5,8 --model triangulation --quantity gdop --size 30,20",
                     png);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.at("width"), "30");
  EXPECT_EQ(row.at("height"), "20");
  EXPECT_EQ(row.at("quantity"), "gdop");
}

// The contract's map is the geometric dilution of precision: without --quantity every model maps
// |det H^-1|, and a deviation the map does not use is said on standard error.
TEST(GdopCli, TheMapIsTheGdopForEveryModelUnlessAQuantityIsGiven) {
  const std::string png = scratch_path("default.png");
  for (const std::string model : {"range", "bearing", "triangulation"}) {
    const std::string args = "--beacons 0,0,30,0,15,20 --model " + model + " --size 40,30";
    const auto plain = gdop_summary(args, png);
    ASSERT_FALSE(plain.empty()) << model;
    EXPECT_EQ(plain.at("quantity"), "gdop") << model;
    EXPECT_EQ(plain, gdop_summary(args + " --quantity gdop", png)) << model;
  }
  const std::string tri = "gdop --beacons 0,0,30,0,15,20 --size 20,20 --out " + png;
  struct Case {
    std::string args, warning;  // warning: "" when none is due
  };
  const std::vector<Case> cases = {
      {" --model triangulation --sigma-deg 0.5", "--sigma-deg is not used by the GDOP map"},
      {" --model triangulation --quantity position --sigma-deg 0.5", ""},
      {" --model triangulation --quantity heading --sigma-deg 0.5", ""},
      {" --model range --quantity position --sigma-deg 0.5", "--sigma-deg is not used by --model"},
      {" --model range --quantity position --sigma-range 2", ""},
      {" --model range --sigma-range 2", "--sigma-range is not used by the GDOP map"},
      {" --model bearing --quantity position --sigma-range 2", "--sigma-range is not used by bear"},
  };
  for (const Case& c : cases) {
    const auto r = run_setloc(tri + c.args);
    EXPECT_EQ(r.exit_code, 0) << c.args << ": " << r.err;
    if (c.warning.empty())
      EXPECT_EQ(r.err, "") << c.args;
    else
      EXPECT_EQ(r.err.rfind("setloc gdop: warning: " + c.warning, 0), 0u)
          << c.args << ": " << r.err;
  }
}

// One end of the scale given alone is kept, the other a decade away when the map's percentile is
// not beyond it: --scale-max 0.01 alone, below the map's P1 (0.313), was replaced by
// [P1, 10 P1] = [0.313, 3.13] while the note said the scale was set by --scale-max.
TEST(GdopCli, OneEndOfTheScaleAloneIsKept) {
  using cli::colour_scale_ends;
  const double min = 0.309, p1 = 0.313, p99 = 22.4;  // the map below, 20 x 20
  cli::GdopOptions o;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(p1, p99));
  o.scale_max = 0.01;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(0.001, 0.01));
  o.scale_max = 10.0;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(p1, 10.0));
  o.scale_max.reset();
  o.scale_min = 1000.0;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(1000.0, 10000.0));
  o.scale_min = 1.0;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(1.0, p99));
  o.scale_max = 2.0;
  EXPECT_EQ(colour_scale_ends(o, min, p1, p99), std::make_pair(1.0, 2.0));
  const auto r = run_setloc(
      "gdop --beacons 0,0,30,0,15,20 --model triangulation --quantity position --size 20,20 "
      "--scale-max 0.01 --out " +
      scratch_path("scale.png"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A bearing deviation beyond half a turn is refused: 1e308 overflowed the covariances, and the
// overflow was counted as singular pixels (214 of 400) where no point is singular.
TEST(GdopCli, SigmaDegBeyondHalfATurnIsRefused) {
  const std::string png = scratch_path("sigma.png");
  const std::string args = "gdop --beacons 0,0,30,0,15,20 --model triangulation --size 20,20 ";
  for (const char* bad : {"1e308", "180.5", "0", "-1", "4.9e-324", "9e-101"}) {
    const auto r = run_setloc(args + "--sigma-deg " + bad + " --out " + png);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(r.err.rfind("--sigma-deg: must be a number of degrees from 1e-100 to 180", 0), 0u)
        << bad << ": " << r.err;
  }
  const auto row = gdop_summary(args.substr(5) + "--quantity position --sigma-deg 180", png);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.at("singular_pixels"), "0");
  // The smallest deviation still maps: no pixel underflows to 0 (4.9e-324 gave a map of zeros).
  const auto tiny = gdop_summary(args.substr(5) + "--quantity position --sigma-deg 1e-100", png);
  ASSERT_FALSE(tiny.empty());
  EXPECT_EQ(tiny.at("singular_pixels"), "0");
  EXPECT_GT(std::stod(tiny.at("min")), 0.0);
}

// --scale-min 2e307 alone made the other end 10 times it, inf, and the ticks' loop never ended
// (a hunt killed it after 10 minutes); --sigma-range 1e308 overflowed into singular pixels.
TEST(GdopCli, ScaleEndsAndRangeSigmasBeyondTheirBoundsAreRefused) {
  const std::string png = scratch_path("bounds.png");
  const std::string args = "gdop --beacons 0,0,30,0,15,20 --size 20,20 --out " + png + " ";
  for (const char* option : {"--scale-min", "--scale-max"}) {
    for (const char* bad : {"2e307", "1e-301"}) {
      const auto r = run_setloc(args + "--model triangulation " + option + " " + bad);
      EXPECT_EQ(r.exit_code, 2) << option << " " << bad;
      EXPECT_EQ(r.err.rfind("setloc: " + std::string(option) + ": must be from 1e-300 to 1e300", 0),
                0u)
          << option << " " << bad << ": " << r.err;
    }
    EXPECT_EQ(run_setloc(args + "--model triangulation " + option + " 1e300").exit_code, 0)
        << option;
  }
  for (const char* bad : {"1e308", "0", "4.9e-324"}) {
    const auto r = run_setloc(args + "--model range --quantity position --sigma-range " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(
        r.err.rfind("setloc: --sigma-range: must be a number of metres from 1e-100 to 1e9", 0), 0u)
        << r.err;
  }
}

TEST(GdopCli, UnusableArgumentsExitTwoNamingTheOption) {
  const std::string png = scratch_path("x.png");
  struct Case {
    std::string args, option;
  };
  const Case cases[] = {
      {"--beacons 1,2,3 --model range --out " + png, "--beacons"},
      {"--beacons 0,0,1,x --model range --out " + png, "--beacons"},
      {"--beacons 0,0,1,1 --model triangulation --out " + png, "--beacons"},
      {"--beacons 0,0,0,0 --model range --out " + png, "--beacons"},
      {"--beacons 0,0,1,1 --model sonar --out " + png, "--model"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --region 1,1,0,2", "--region"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --region 1,2,3", "--region"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --size 0,10", "--size"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --size 10", "--size"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --resolution 1e-9", "--resolution"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --quantity heading", "--quantity"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --sigma-deg 0", "--sigma-deg"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --scale-min -1", "--scale-min"},
      {"--beacons 0,0,1,1 --model range --out /nonexistent-dir/x.png", "--out"},
      {"--beacons 0,0,1,1 --model range", "--out"},
      {"--beacons 0,0,1,1 --out " + png, "--model"},
      {"--beacons 0,0,1,1 --model range --out " + png + " --region -1e308,-1e308,1e308,1e308",
       "--region: coordinates must be finite and within +-1e100"},
      {"--beacons 0,0,1,1e101 --model range --out " + png,
       "--beacons: coordinates must be finite and within +-1e100"},
  };
  for (const Case& c : cases) {
    const auto r = run_setloc("gdop " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.option), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace setloc::testing
