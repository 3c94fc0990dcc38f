// `setloc simulate2d` through the real command: the files and columns of
// docs/cli.md, the point counts, the paper's small errors away from
// the singular set, reproducibility across thread counts, argument errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "figure_files.hpp"
#include "run_command.hpp"

namespace setloc::testing {
namespace {

namespace fs = std::filesystem;

const char* const kConfigs[] = {"noncollinear-ccw", "noncollinear-cw", "collinear-1-middle",
                                "collinear-3-middle", "collinear-2-middle"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

// summary.csv as config -> column -> value.
using Summary = std::map<std::string, std::map<std::string, std::string>>;

Summary read_summary(const std::string& text, std::vector<std::string>* header_out = nullptr) {
  const auto lines = lines_of(text);
  Summary s;
  if (lines.empty()) return s;
  const auto header = split(lines[0]);
  if (header_out) *header_out = header;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto fields = split(lines[i]);
    EXPECT_EQ(fields.size(), header.size()) << lines[i];
    for (std::size_t k = 0; k < header.size() && k < fields.size(); ++k) {
      s[fields[0]][header[k]] = fields[k];
    }
  }
  return s;
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = scratch_path(name);
  fs::remove_all(dir);
  return dir;
}

void expect_outputs(const std::string& dir, int points_per_side, const CommandResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* c : kConfigs) {
    for (const char* kind : {"position", "orientation"}) {
      const std::string path = dir + "/" + c + "-" + kind + ".png";
      std::string error;
      const auto image = read_png(path, &error);
      ASSERT_TRUE(image.has_value()) << path << ": " << error;
      // The map (one pixel per point, or enlarged) plus axes and the scale bar.
      EXPECT_GT(image->width, points_per_side) << path;
      EXPECT_GT(image->height, points_per_side) << path;
      EXPECT_EQ(image->channels, 1) << path << " is a grey map";
    }
  }
  std::vector<std::string> header;
  const std::string csv = read_file(dir + "/summary.csv");
  const Summary s = read_summary(csv, &header);
  for (const char* column : {"config", "points", "median_position_error", "p95_position_error",
                             "median_orientation_error_deg", "singular"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  }
  EXPECT_EQ(lines_of(csv).size(), 6u);
  ASSERT_EQ(s.size(), 5u);
  for (const char* c : kConfigs) {
    ASSERT_TRUE(s.count(c)) << c;
    EXPECT_EQ(std::stoll(s.at(c).at("points")),
              static_cast<long long>(points_per_side) * points_per_side)
        << c;
  }
  EXPECT_EQ(r.out, csv) << "the summary is also printed on standard output";
}

TEST(Simulate2dCli, StepOneWritesTenGreyMapsAndFiveSummaryRowsOf10201Points) {
  const std::string dir = fresh_dir("out");
  const auto r = run_setloc("simulate2d --out " + dir + " --step 1");
  expect_outputs(dir, 101, r);
  EXPECT_EQ(r.err, "") << "no progress when standard error is not a terminal";
}

TEST(Simulate2dCli, TheDefaultStepCoversTheSquareWith1002001PointsAndSmallErrors) {
  const std::string dir = fresh_dir("out");
  const auto r = run_setloc("simulate2d --out " + dir);
  expect_outputs(dir, 1001, r);
  const Summary s = read_summary(read_file(dir + "/summary.csv"));
  for (const char* c : {"noncollinear-ccw", "noncollinear-cw"}) {
    // Esteves, Carvalho & Couto 2006, Sec. IV: with a 1 degree goniometer the errors are small
    // except near the circle through the beacons.
    EXPECT_LT(std::stod(s.at(c).at("median_position_error")), 1.0) << c;
    EXPECT_LT(std::stod(s.at(c).at("median_orientation_error_deg")), 1.0) << c;
    EXPECT_EQ(s.at(c).at("singular"), "0") << c;
  }
  for (const char* c : {"collinear-1-middle", "collinear-3-middle", "collinear-2-middle"}) {
    EXPECT_LT(std::stod(s.at(c).at("median_position_error")), 1.0) << c;
    // Near the line the rounded bearings make the beacons look collinear: no fix.
    EXPECT_GT(std::stoll(s.at(c).at("singular")), 0) << c;
  }
  for (const char* c : kConfigs) {
    // Fig. 5: the errors are large near the circle (or line) and small far from it.
    EXPECT_GT(std::stod(s.at(c).at("median_position_error_near")),
              5.0 * std::stod(s.at(c).at("median_position_error_far")))
        << c;
    EXPECT_GT(std::stoll(s.at(c).at("near_points")), 0) << c;
    EXPECT_GT(std::stoll(s.at(c).at("far_points")), 0) << c;
  }
}

// A zone without points has empty medians, not inf (inf is for points without a fix at the
// median's rank): a square of side 1e-300 lies far from every singular set.
TEST(Simulate2dCli, AZoneWithoutPointsHasEmptyMedians) {
  const std::string dir = fresh_dir("empty-zone");
  const auto r = run_setloc("simulate2d --out " + dir + " --side 1e-300 --step 1e-301");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Summary s = read_summary(r.out);
  ASSERT_EQ(s.size(), 5u) << r.out;
  for (const char* c : kConfigs) {
    const auto& row = s.at(c);
    EXPECT_EQ(row.at("near_points"), "0") << c;
    EXPECT_EQ(row.at("median_position_error_near"), "") << c;
    EXPECT_EQ(row.at("median_orientation_error_deg_near"), "") << c;
    EXPECT_EQ(row.at("far_points"), "121") << c;
    EXPECT_NE(row.at("median_position_error_far"), "") << c;
  }
}

// The zones are decided exactly at the thresholds: with --step 1 the line of collinear beacons,
// 3x - 4y + 50 = 0, has 52 grid points at distance exactly 2 (near) and 52 at exactly 10 (not
// far). Counted exactly: 531 within 2, 7650 beyond 10 (the rounded distance gave 518 and 7668).
TEST(Simulate2dCli, GridPointsExactlyAtAZoneThresholdAreClassifiedExactly) {
  long long near = 0, far = 0;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      const long long c = std::llabs(3LL * i - 4LL * j + 50);  // 5 times the distance
      near += c <= 10;
      far += c > 50;
    }
  }
  ASSERT_EQ(near, 531);
  ASSERT_EQ(far, 7650);
  const std::string dir = fresh_dir("ties");
  const auto r = run_setloc("simulate2d --out " + dir + " --step 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Summary s = read_summary(r.out);
  for (const char* c : {"collinear-1-middle", "collinear-3-middle", "collinear-2-middle"}) {
    ASSERT_TRUE(s.count(c)) << r.out;
    EXPECT_EQ(s.at(c).at("near_points"), "531") << c;
    EXPECT_EQ(s.at(c).at("far_points"), "7650") << c;
  }
}

TEST(Simulate2dCli, TheSameSeedGivesIdenticalFilesForOneAndTwoThreads) {
  const std::string one = fresh_dir("one"), two = fresh_dir("two"), other = fresh_dir("other");
  ASSERT_EQ(run_setloc("simulate2d --out " + one + " --step 0.5 --seed 7 --threads 1").exit_code,
            0);
  ASSERT_EQ(run_setloc("simulate2d --out " + two + " --step 0.5 --seed 7 --threads 2").exit_code,
            0);
  ASSERT_EQ(run_setloc("simulate2d --out " + other + " --step 0.5 --seed 8").exit_code, 0);
  for (const char* c : kConfigs) {
    for (const char* kind : {"-position.png", "-orientation.png"}) {
      EXPECT_EQ(read_file(one + "/" + c + kind), read_file(two + "/" + c + kind)) << c << kind;
    }
  }
  EXPECT_EQ(read_file(one + "/summary.csv"), read_file(two + "/summary.csv"));
  EXPECT_NE(read_file(one + "/summary.csv"), read_file(other + "/summary.csv"))
      << "another seed draws other headings";
}

TEST(Simulate2dCli, ExactBearingsGiveErrorsAtTheRoundingLevel) {
  const std::string dir = fresh_dir("out");
  const auto r = run_setloc("simulate2d --out " + dir + " --step 2 --resolution-deg 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Summary s = read_summary(r.out);
  for (const char* c : kConfigs) {
    EXPECT_LT(std::stod(s.at(c).at("median_position_error")), 1e-10) << c;
    EXPECT_LT(std::stod(s.at(c).at("median_orientation_error_deg")), 1e-10) << c;
  }
}

TEST(Simulate2dCli, BeaconLabelsDoNotChangeTheErrorsOnlyTheGeometryDoes) {
  // The clockwise configuration is the counterclockwise one relabelled, as are
  // the three collinear ones: the fix, and so the error, is the same point.
  const std::string dir = fresh_dir("out");
  const auto r = run_setloc("simulate2d --out " + dir + " --step 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Summary s = read_summary(r.out);
  const auto near = [&](const char* a, const char* b, const char* column) {
    EXPECT_NEAR(std::stod(s.at(a).at(column)), std::stod(s.at(b).at(column)),
                1e-6 * std::stod(s.at(a).at(column)))
        << a << " " << b << " " << column;
  };
  near("noncollinear-ccw", "noncollinear-cw", "median_position_error");
  near("noncollinear-ccw", "noncollinear-cw", "p95_position_error");
  near("collinear-1-middle", "collinear-2-middle", "median_position_error");
  near("collinear-3-middle", "collinear-2-middle", "p95_position_error");
}

TEST(Simulate2dCli, UnusableArgumentsExitTwoNamingTheOption) {
  const std::string dir = fresh_dir("out");
  struct Case {
    std::string args, message;
  };
  const std::string file = scratch_path("a_file");
  write_file(file, "x");
  const Case cases[] = {
      {"--out " + dir + " --step 0", "--step"},
      {"--out " + dir + " --step -0.5", "--step"},
      {"--out " + dir + " --step 0.0001", "--step"},
      {"--out " + dir + " --resolution-deg -1", "--resolution-deg"},
      {"--out " + file + "/sub --step 1", "--out"},
      {"--out " + file + " --step 1", "--out"},
      {"--step 1", "--out"},
      {"--out " + dir + " --method nope", "--method"},
  };
  for (const Case& c : cases) {
    const auto r = run_setloc("simulate2d " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace setloc::testing
