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

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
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

// The header and the fields of the one result row of a one-row input, which must exit 0.
struct OneRow {
  std::string header;
  std::vector<std::string> row;
  std::string err;
};

OneRow triangulate_one_row(const std::string& input) {
  const auto r = run_setloc("triangulate " + kBeacons, input);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  EXPECT_EQ(lines.size(), 2u) << r.out;
  if (lines.size() < 2) return {"", {}, r.err};
  return {lines[0], split(lines[1]), r.err};
}

TEST(TriangulateCli, ACopiedColumnNamedLikeAResultColumnIsCopiedWithAWarning) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const OneRow r = triangulate_one_row("status,lambda1,lambda2,lambda3,x\nkept," + good + ",7\n");
  EXPECT_EQ(r.header, "status,x,x,y,theta,status");
  ASSERT_EQ(r.row.size(), 6u);
  EXPECT_EQ(r.row[0], "kept");
  EXPECT_EQ(r.row[1], "7");
  EXPECT_EQ(r.row[5], "ok");
  EXPECT_EQ(r.err,
            "warning: <stdin>: line 1: copied column status has the name of a result column: the "
            "output header names it twice, the copy first\n"
            "warning: <stdin>: line 1: copied column x has the name of a result column: the output "
            "header names it twice, the copy first\n");
}

TEST(TriangulateCli, ByteOrderMarkAndCrlfLineEndsAreAccepted) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const OneRow r = triangulate_one_row("\xEF\xBB\xBFlambda1,lambda2,lambda3\r\n" + good + "\r\n");
  EXPECT_EQ(r.header, "x,y,theta,status");
  ASSERT_FALSE(r.row.empty());
  EXPECT_EQ(r.row.back(), "ok");
}

// theta is in (-180, 180]: a true heading of 180 must not come out a hair above -180, 360
// degrees away for anyone who compares without wrapping.
TEST(TriangulateCli, AHeadingOfAHalfTurnIsWrittenOneEightyAndNearItKeepsItsSide) {
  std::mt19937_64 rng(180);
  std::uniform_real_distribution<double> pos(-20.0, 30.0);
  std::string rows = "lambda1,lambda2,lambda3\n";
  const double headings[] = {180.0, -180.0, 540.0, 179.999, -179.999};
  int n = 0;
  for (int i = 0; i < 200; ++i) {
    const Pose p{pos(rng), pos(rng), headings[i % 5]};
    if (std::hypot(p.x - 5.0, p.y - 39.0 / 16.0) < 8.0) continue;  // away from the circle
    rows += bearing_row(p) + "\n";
    ++n;
  }
  for (const char* method : {"ggt", "total"}) {
    const auto r = run_setloc("triangulate " + kBeacons + " --method " + method, rows);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = lines_of(r.out);
    ASSERT_EQ(static_cast<int>(lines.size()), n + 1);
    int half_turns = 0;
    for (int i = 1; i <= n; ++i) {
      const auto f = split(lines[i]);
      ASSERT_EQ(f[3], "ok") << lines[i];
      const double theta = std::stod(f[2]);
      EXPECT_GT(theta, -180.0);
      EXPECT_LE(theta, 180.0);
      if (std::fabs(std::fabs(theta) - 180.0) < 1e-6) {
        EXPECT_GT(theta, 179.0) << method << " row " << i;  // 180 or a hair below, not -180
        ++half_turns;
      } else {
        EXPECT_NEAR(std::fabs(theta), 179.999, 1e-6) << method << " row " << i;
      }
    }
    EXPECT_GT(half_turns, n / 2) << method;
  }
}

TEST(TriangulateCli, CarriageReturnOnlyLineEndsAreNamedNotAMissingColumn) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const auto r = run_setloc("triangulate " + kBeacons, "lambda1,lambda2,lambda3\r" + good + "\r");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "<stdin>: line 1: column 24: a carriage return inside a line")) << r.err;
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

// The records of an RFC 4180 CSV text, each as its fields (unquoted); fails the test on text
// that is not well-formed.
std::vector<std::vector<std::string>> csv_records(const std::string& text) {
  std::vector<std::vector<std::string>> records(1, std::vector<std::string>(1));
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    std::string& field = records.back().back();
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      EXPECT_TRUE(field.empty() && !was_quoted) << "a stray quote at byte " << i;
      quoted = was_quoted = true;
    } else if (c == ',') {
      records.back().emplace_back();
      was_quoted = false;
    } else if (c == '\n') {
      records.emplace_back(1);
      was_quoted = false;
    } else {
      EXPECT_FALSE(was_quoted) << "text after a closing quote at byte " << i;
      field.push_back(c);
    }
  }
  EXPECT_FALSE(quoted) << "a quote left open";
  if (records.back().size() == 1 && records.back()[0].empty()) records.pop_back();
  return records;
}

TEST(TriangulateCli, AnUnsplittableRowIsInvalidWithEmptyPassthroughColumns) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const auto r = run_setloc("triangulate " + kBeacons,
                            "id,lambda1,lambda2,lambda3\n"
                            "\"abc," +
                                good +
                                "\n"  // a quote left open
                                "x," +
                                good +
                                "\n"
                                "ab\"c," +
                                good +
                                "\n"  // a quote inside an unquoted field
                                "\"a\"b," +
                                good +
                                "\n"  // text after a closing quote
                                "\" q \" ," +
                                good + "\n");  // blanks around quotes: fine
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 6u) << r.out;
  EXPECT_EQ(lines[1], ",,,,invalid");
  EXPECT_EQ(split(lines[2]).front(), "x");
  EXPECT_EQ(split(lines[2]).back(), "ok");
  EXPECT_EQ(lines[3], ",,,,invalid");
  EXPECT_EQ(lines[4], ",,,,invalid");
  EXPECT_EQ(lines[5].substr(0, 6), "\" q \",");
  EXPECT_EQ(split(lines[5]).back(), "ok");
  EXPECT_TRUE(has(r.err, "line 2: unterminated quoted field (the quote at column 1 is not closed)"))
      << r.err;
  EXPECT_TRUE(has(r.err, "line 4: column 3: a quote inside an unquoted field")) << r.err;
  EXPECT_TRUE(has(r.err, "line 5: column 4: text after the closing quote")) << r.err;
  const auto records = csv_records(r.out);
  ASSERT_EQ(records.size(), 6u);
  for (const auto& rec : records) EXPECT_EQ(rec.size(), 5u);
}

TEST(TriangulateCli, AQuotedFieldWithALineEndIsOneRecordAndTheLinesAfterItKeepTheirNumbers) {
  const std::string good = bearing_row({3.0, 2.0, 10.0});
  const auto r = run_setloc("triangulate " + kBeacons,
                            "id,lambda1,lambda2,lambda3\n"
                            "\"multi\nline\"," +
                                good + "\nz,1,x,3\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto records = csv_records(r.out);
  ASSERT_EQ(records.size(), 3u) << r.out;
  EXPECT_EQ(records[1][0], "multi\nline");
  EXPECT_EQ(records[1][4], "ok");
  EXPECT_EQ(records[2][4], "invalid");
  EXPECT_TRUE(has(r.err, "line 4: lambda2 is not a number")) << r.err;
}

TEST(TriangulateCli, EveryRecordGivesOneWellFormedRowAcrossChunksAndThreads) {
  // Quoted fields with line ends and stray quotes, over several chunks of the reader.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> pos(-20.0, 30.0), head(-179.0, 179.0);
  std::string csv = "id,lambda1,lambda2,lambda3\n";
  std::size_t records = 0, stray = 0;
  for (int i = 0; i < 60000; ++i) {
    std::string id = std::to_string(i);
    if (i % 997 == 3) id = "\"" + id + "\nsecond line\r\nthird\"";
    if (i % 1009 == 5) {
      id = "\"" + id;  // left open
      ++stray;
    }
    csv += id + "," + bearing_row({pos(rng), pos(rng), head(rng)}) + "\n";
    ++records;
  }
  const auto one = run_setloc("triangulate " + kBeacons + " --threads 1", csv);
  const auto two = run_setloc("triangulate " + kBeacons + " --threads 2", csv);
  ASSERT_EQ(one.exit_code, 0);
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(one.err, two.err);
  const auto rows = csv_records(one.out);
  ASSERT_EQ(rows.size(), records + 1);
  std::size_t invalid = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 5u);
    if (row[4] == "invalid") ++invalid;
  }
  EXPECT_EQ(invalid, stray);
  EXPECT_EQ(lines_of(one.err).size(), stray);
}

// Bearings of a pose, each plus noise (degrees) and shifted by whole turns.
std::string noisy_row(const Pose& p, double noise, int turns) {
  std::ostringstream row;
  row.precision(17);
  for (int k = 0; k < 3; ++k) {
    const double deg = std::atan2(kBy[k] - p.y, kBx[k] - p.x) * 180.0 / std::numbers::pi -
                       p.theta_deg + noise * (k - 1) + 360.0 * turns * (k - 1);
    row << (k ? "," : "") << deg;
  }
  return row.str();
}

TEST(TriangulateCli, BearingsOfARealPoseAreOkAndTheSameHalfATurnOffAreOkWithAWarning) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-40.0, 50.0), head(-180.0, 180.0), noise(-0.5, 0.5);
  std::uniform_int_distribution<int> turns(-2, 2), beacon(0, 2);
  const double cx = 5.0, cy = (64.0 - 25.0) / 16.0, rr = std::hypot(5.0, cy);
  std::vector<Pose> poses;
  std::string exact = "lambda1,lambda2,lambda3\n", noisy = exact, flipped = exact;
  while (poses.size() < 4000) {
    const Pose p{pos(rng), pos(rng), head(rng)};
    if (std::fabs(std::hypot(p.x - cx, p.y - cy) - rr) < 0.5) continue;  // the singular circle
    bool near_beacon = false;
    for (int k = 0; k < 3; ++k) near_beacon |= std::hypot(p.x - kBx[k], p.y - kBy[k]) < 0.1;
    if (near_beacon) continue;
    poses.push_back(p);
    exact += noisy_row(p, 0.0, turns(rng)) + "\n";
    noisy += noisy_row(p, noise(rng), 0) + "\n";
    // One bearing half a turn off: the same circles, no pose.
    std::vector<std::string> f = split(bearing_row(p));
    const int k = beacon(rng);
    f[k] = std::to_string(std::stod(f[k]) + 180.0);
    flipped += f[0] + "," + f[1] + "," + f[2] + "\n";
  }
  // Every row `ok` at its pose, within tol.
  const auto expect_poses = [&](const std::vector<std::string>& lines, double tol,
                                const char* method) {
    ASSERT_EQ(lines.size(), poses.size() + 1);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto f = split(lines[i + 1]);
      ASSERT_EQ(f.size(), 4u);
      ASSERT_EQ(f[3], "ok") << method << " " << i;
      EXPECT_NEAR(std::stod(f[0]), poses[i].x, tol) << method;
      EXPECT_NEAR(std::stod(f[1]), poses[i].y, tol) << method;
    }
  };
  for (const char* method : {"ggt", "total"}) {
    const std::string cmd = "triangulate " + kBeacons + " --method " + method;
    auto r = run_setloc(cmd, exact);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << method << ": " << r.err.substr(0, 500);
    auto lines = lines_of(r.out);
    expect_poses(lines, 1e-6, method);
    r = run_setloc(cmd, noisy);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << method << ": " << r.err.substr(0, 500);
    lines = lines_of(r.out);
    for (std::size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(split(lines[i]).back(), "ok");
    // A bearing half a turn off keeps the circles, so the fix is the pose, `ok`, with a warning
    // per row; --inconsistent invalid refuses the rows instead.
    r = run_setloc(cmd, flipped);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    lines = lines_of(r.out);
    expect_poses(lines, 1e-4, method);  // the flipped bearing is written to 6 decimals
    const auto warnings = lines_of(r.err);
    ASSERT_EQ(warnings.size(), poses.size());
    EXPECT_TRUE(has(warnings[0], ": warning: no pose sees the beacons at these bearings"))
        << warnings[0];
    r = run_setloc(cmd + " --inconsistent invalid", flipped);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    lines = lines_of(r.out);
    ASSERT_EQ(lines.size(), poses.size() + 1);
    for (std::size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(lines[i], ",,,invalid") << method;
    EXPECT_EQ(lines_of(r.err).size(), poses.size());
  }
}

// `invalid` is a row with a missing or non-numeric value (docs/cli.md): numeric bearings that no
// pose gives are `ok` with their fix and a warning naming the beacon, or with --inconsistent
// invalid, `invalid` without a fix.
TEST(TriangulateCli, BearingsNoPoseCanProduceAreOkWithAWarningOrInvalidOnRequest) {
  for (const char* method : {"ggt", "total"}) {
    const std::string cmd = "triangulate --beacons 0,0,30,0,15,20 --method " + std::string(method);
    const std::string rows = "id,lambda1,lambda2,lambda3\nc,0,200,100\nd,300,200,100\n";
    auto r = run_setloc(cmd, rows);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = lines_of(r.out);
    ASSERT_EQ(lines.size(), 3u);
    for (int i = 1; i <= 2; ++i) {
      const auto f = split(lines[i]);
      ASSERT_EQ(f.size(), 5u) << lines[i];
      EXPECT_EQ(f[4], "ok") << method;
      EXPECT_TRUE(std::isfinite(std::stod(f[1])) && std::isfinite(std::stod(f[2])));
    }
    EXPECT_TRUE(has(r.err,
                    "line 2: warning: no pose sees the beacons at these bearings (from "
                    "the fix, "))
        << r.err;
    EXPECT_TRUE(has(r.err, "line 3: warning: no pose sees the beacons at these bearings")) << r.err;
    r = run_setloc(cmd + " --inconsistent invalid", rows);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "id,x,y,theta,status\nc,,,,invalid\nd,,,,invalid\n") << method;
    EXPECT_TRUE(has(r.err, "line 2: no pose sees the beacons at these bearings (from the fix, "))
        << r.err;
    EXPECT_TRUE(has(r.err, "line 3: no pose sees the beacons at these bearings")) << r.err;
  }
  const auto r =
      run_setloc("triangulate --beacons 0,0,30,0,15,20", "lambda1,lambda2,lambda3\n0,200,100\n");
  EXPECT_TRUE(has(r.err, "beacon 3 is at 280 deg, not 100 deg")) << r.err;
}

TEST(TriangulateCli, AnUnderflowingBearingIsZeroAndAnOverflowingOneIsOutOfRange) {
  // Heading towards beacon 1: lambda1 = 0.
  const double heading = std::atan2(kBy[0] - 2.0, kBx[0] - 3.0) * 180.0 / std::numbers::pi;
  std::vector<std::string> f = split(bearing_row({3.0, 2.0, heading}));
  const std::string rest = "," + f[1] + "," + f[2] + "\n";
  const auto r =
      run_setloc("triangulate " + kBeacons, "lambda1,lambda2,lambda3\n0" + rest + "1e-400" + rest +
                                                "1e400" + rest + "+-0" + rest);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(split(lines[1]).back(), "ok");
  EXPECT_EQ(lines[2], lines[1]);
  EXPECT_EQ(lines[3], ",,,invalid");
  EXPECT_EQ(lines[4], ",,,invalid");
  EXPECT_TRUE(has(r.err, "line 4: lambda1 is out of range (beyond the largest double): '1e400'"))
      << r.err;
  EXPECT_TRUE(has(r.err, "line 5: lambda1 is not a number: '+-0'")) << r.err;
}

TEST(TriangulateCli, BeaconsTooCloseOrTooFarForTheSolversAreRefusedUpFront) {
  const struct {
    std::string beacons, message;
  } cases[] = {
      {"0,0,1e-300,0,15,20", "--beacons: beacons 1 and 2 are 1e-300 apart, less than 1e-12 times"},
      {"0,0,30,0,30,1e-13", "--beacons: beacons 2 and 3 are 1e-13 apart"},
      {"1e308,0,-1e308,0,0,1e308", "--beacons: beacons 1 and 2 are farther apart than a double"},
      {"0,0,1e31,0,0,1e31", "--beacons: the largest distance between two beacons is 1.41e+31"},
      {"0,0,1e-31,0,0,1e-31", "it must be between 1e-30 and 1e+30"},
      {"+-0,0,30,0,15,20", "--beacons: item 1 ('+-0') is not a finite number"},
      {"1e400,0,30,0,15,20", "--beacons: item 1 ('1e400') is out of range"},
  };
  for (const auto& c : cases) {
    const auto r =
        run_setloc("triangulate --beacons " + c.beacons, "lambda1,lambda2,lambda3\n1,2,3\n");
    EXPECT_EQ(r.exit_code, 2) << c.beacons;
    EXPECT_TRUE(r.out.empty()) << c.beacons;
    EXPECT_TRUE(has(r.err, c.message)) << c.beacons << ": " << r.err;
  }
  // Within the range, the fixes scale with the beacons.
  for (const double scale : {1e-25, 1e25}) {
    std::ostringstream beacons, row;
    beacons.precision(17);
    row.precision(17);
    beacons << "--beacons " << kBx[0] * scale << "," << kBy[0] * scale << "," << kBx[1] * scale
            << "," << kBy[1] * scale << "," << kBx[2] * scale << "," << kBy[2] * scale;
    for (const char* method : {"ggt", "total"}) {
      const auto r = run_setloc("triangulate " + beacons.str() + " --method " + method,
                                "lambda1,lambda2,lambda3\n" + bearing_row({3.0, 2.0, 10.0}) + "\n");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const auto f = split(lines_of(r.out).at(1));
      ASSERT_EQ(f.back(), "ok") << scale << method << r.err;
      EXPECT_NEAR(std::stod(f[0]) / scale, 3.0, 1e-9);
      EXPECT_NEAR(std::stod(f[1]) / scale, 2.0, 1e-9);
    }
  }
}

TEST(TriangulateCli, ADirectoryAnOverlongHeaderAndAnEmptyBeaconsValueAreNamed) {
  auto r = run_setloc("triangulate " + kBeacons + " " + ::testing::TempDir());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, ": is a directory")) << r.err;
  const std::string path = scratch_path("long.csv");
  write_file(path, std::string(std::size_t{3} << 20, 'h') + "\n1,2,3\n");
  r = run_setloc("triangulate " + kBeacons + " " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, path + ": line 1: header longer than 1 MiB")) << r.err;
  write_file(path, "lambda1,lambda2,lambda3\n1,2,3\n");
  r = run_setloc("triangulate --beacons= " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "--beacons: expected 6 numbers X1,Y1,X2,Y2,X3,Y3, got '" + path +
                             "' (an empty --beacons= takes the next argument as its value)"))
      << r.err;
  r = run_setloc("triangulate --threads -1 " + kBeacons + " " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      has(r.err, "--threads: must be a whole number from 0 to 1024 (0: all cores), not '-1'"))
      << r.err;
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
