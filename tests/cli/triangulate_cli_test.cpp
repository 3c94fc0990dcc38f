// `setloc triangulate` through the real command: the contract of
// docs/cli.md, row by row.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "run_command.hpp"

namespace setloc::testing {
namespace {

const std::string kBeacons = "--beacons 0,0,10,0,5,8";
constexpr double kBx[3] = {0.0, 10.0, 5.0};
constexpr double kBy[3] = {0.0, 0.0, 8.0};

struct Pose {
  double x, y, theta_deg;
};

std::string bearing_row(const Pose& p) {
  std::ostringstream row;
  row.precision(17);
  for (int k = 0; k < 3; ++k) {
    const double deg =
        std::atan2(kBy[k] - p.y, kBx[k] - p.x) * 180.0 / std::numbers::pi - p.theta_deg;
    row << (k ? "," : "") << deg;
  }
  return row.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

TEST(TriangulateCli, FixesEveryRowAndCopiesPassthroughColumnsInOrder) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-20.0, 30.0), head(-179.0, 179.0);
  std::vector<Pose> poses;
  std::string csv = "id,lambda1,lambda2,lambda3,time\n";
  for (int i = 0; i < 500; ++i) {
    Pose p{pos(rng), pos(rng), head(rng)};
    // keep away from the circle through the beacons and from the beacons
    const double cx = 5.0, cy = (64.0 - 25.0) / 16.0, r = std::hypot(5.0, cy);
    if (std::fabs(std::hypot(p.x - cx, p.y - cy) - r) < 1.0) continue;
    poses.push_back(p);
    csv += "r" + std::to_string(i) + "," + bearing_row(p) + "," + std::to_string(i * 10) + "\n";
  }
  for (const char* method : {"ggt", "total"}) {
    const auto r = run_setloc("triangulate " + kBeacons + " --method " + method + " -", csv);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = lines_of(r.out);
    ASSERT_EQ(lines.size(), poses.size() + 1);
    EXPECT_EQ(lines[0], "id,time,x,y,theta,status");
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto f = split(lines[i + 1]);
      ASSERT_EQ(f.size(), 6u) << lines[i + 1];
      EXPECT_EQ(f[5], "ok");
      EXPECT_NEAR(std::stod(f[2]), poses[i].x, 1e-6) << method << " " << lines[i + 1];
      EXPECT_NEAR(std::stod(f[3]), poses[i].y, 1e-6) << method;
      EXPECT_NEAR(std::stod(f[4]), poses[i].theta_deg, 1e-6) << method;
    }
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
}

TEST(TriangulateCli, BadRowsAreInvalidInTheirPlaceWithALineMessage) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const std::string csv =
      "id,lambda1,lambda2,lambda3\n"
      "a," +
      good +
      "\n"
      "b,12,abc,40\n"  // non-numeric
      "c,12,,40\n"     // empty value
      "d,12,30\n"      // short row
      "e,1,2,3,4\n"    // long row
      "f,nan,2,3\n"    // not finite
      "\n"             // empty row
      "g," +
      good + "\n";
  const auto r = run_setloc("triangulate " + kBeacons, csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 9u) << r.out;
  EXPECT_EQ(split(lines[1]).back(), "ok");
  EXPECT_EQ(lines[2], "b,,,,invalid");
  EXPECT_EQ(lines[3], "c,,,,invalid");
  EXPECT_EQ(lines[4], "d,,,,invalid");
  EXPECT_EQ(lines[5], "e,,,,invalid");
  EXPECT_EQ(lines[6], "f,,,,invalid");
  EXPECT_EQ(lines[7], ",,,,invalid");
  EXPECT_EQ(split(lines[8]).back(), "ok");
  EXPECT_NE(r.err.find("line 3: lambda2 is not a number"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: lambda2 is empty"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 5: expected 4 fields, found 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 6: expected 4 fields, found 5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 7: lambda1 is not finite"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 8: empty row"), std::string::npos) << r.err;
}

TEST(TriangulateCli, SingularRowsSayWhyAndPrintNoNumbers) {
  // On beacon 1 and on the circle through the three beacons.
  const double cy = (64.0 - 25.0) / 16.0, rr = std::hypot(5.0, cy);
  const Pose on_circle{5.0 + rr * std::cos(-2.0), cy + rr * std::sin(-2.0), 0.0};
  const std::string csv = "lambda1,lambda2,lambda3\n" + bearing_row(on_circle) + "\n";
  const auto r = run_setloc("triangulate " + kBeacons, csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], ",,,singular");
  EXPECT_NE(r.err.find("line 2: singular"), std::string::npos) << r.err;
}

TEST(TriangulateCli, AMissingColumnIsUnusableInputNamingFileAndLine) {
  const std::string path = scratch_path("in.csv");
  write_file(path, "id,lambda1,lambda3\n1,2,3\n");
  const auto r = run_setloc("triangulate " + kBeacons + " " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": line 1: missing column lambda2"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(TriangulateCli, EmptyInputAndMissingFileAreUnusableInput) {
  auto r = run_setloc("triangulate " + kBeacons, "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("<stdin>: empty input"), std::string::npos) << r.err;
  r = run_setloc("triangulate " + kBeacons + " /nonexistent/angles.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/angles.csv: cannot open"), std::string::npos) << r.err;
}

TEST(TriangulateCli, HeaderOnlyGivesHeaderOnly) {
  const auto r = run_setloc("triangulate " + kBeacons, "t,lambda1,lambda2,lambda3\n");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "t,x,y,theta,status\n");
}

TEST(TriangulateCli, ByteOrderMarkAndCrlfLineEndsAreAccepted) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const auto r = run_setloc("triangulate " + kBeacons,
                            "\xEF\xBB\xBFlambda1,lambda2,lambda3\r\n" + good + "\r\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "x,y,theta,status");
  EXPECT_EQ(split(lines[1]).back(), "ok");
}

TEST(TriangulateCli, BadBeaconArgumentsAreUnusableArguments) {
  for (const std::string beacons :
       {"--beacons 1,2,3", "--beacons 0,0,0,0,5,8", "--beacons a,b,c,d,e,f"}) {
    const auto r = run_setloc("triangulate " + beacons, "lambda1,lambda2,lambda3\n");
    EXPECT_EQ(r.exit_code, 2) << beacons;
    EXPECT_NE(r.err.find("--beacons"), std::string::npos) << r.err;
  }
  const auto r = run_setloc("triangulate " + kBeacons + " --method nope", "");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(TriangulateCli, OutputIsIdenticalForOneAndTwoThreadsOnManyChunks) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> pos(-20.0, 30.0), head(-179.0, 179.0);
  std::string csv = "id,lambda1,lambda2,lambda3\n";
  for (int i = 0; i < 120000; ++i) {
    csv += std::to_string(i) + "," + bearing_row({pos(rng), pos(rng), head(rng)}) + "\n";
    if (i % 1000 == 7) csv += std::to_string(i) + ",x,1,2\n";
  }
  const auto one = run_setloc("triangulate " + kBeacons + " --threads 1", csv);
  const auto two = run_setloc("triangulate " + kBeacons + " --threads 2", csv);
  ASSERT_EQ(one.exit_code, 0);
  ASSERT_EQ(two.exit_code, 0);
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.err, two.err);
  const auto lines = lines_of(one.out);
  ASSERT_EQ(lines.size(), 120000u + 120u + 1u);
  // ids come back in input order
  std::size_t expected = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t id = std::stoul(lines[i].substr(0, lines[i].find(',')));
    ASSERT_GE(id, expected);
    expected = id;
  }
}

TEST(TriangulateCli, HelpDescribesEveryOption) {
  const auto r = run_setloc("triangulate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--beacons", "--method", "--threads", "lambda1"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

}  // namespace
}  // namespace setloc::testing
