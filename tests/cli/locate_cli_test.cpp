// `setloc locate` through the real command: the JSON contract, errors named
// by their JSON path, exit codes, --jsonl order.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace setloc::testing {
namespace {

using nlohmann::json;

const std::string kScene = std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_scene.json";

json example() { return json::parse(read_file(kScene)); }

CommandResult locate_json(const json& scene, const std::string& args = "") {
  return run_setloc("locate " + args + " -", scene.dump());
}

TEST(LocateCli, TheBundledSceneEndsWithOneCandidateAndItsPose) {
  const auto r = run_setloc("locate " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["status"], "unique");
  ASSERT_GE(out["stops"].size(), 2u);
  EXPECT_GT(out["stops"][0]["candidates"].size(), 1u);
  for (const char* key : {"boxes_evaluated", "paving_ms", "total_ms"})
    EXPECT_TRUE(out["stats"].contains(key)) << key;
  const json& pose = out["pose"];
  for (const char* key :
       {"stop", "position", "rotation", "rpy_deg", "quaternion", "r", "association"}) {
    EXPECT_TRUE(pose.contains(key)) << key;
  }
  // Truth of the example: the vehicle starts at (14, -18, 0) heading 35 degrees
  // and moves 1 m per stop; beacon k is measurement (1, 2, 0)[k].
  const int stop = pose["stop"];
  const double x = 14.0 + stop * std::cos(35.0 * M_PI / 180),
               y = -18.0 + stop * std::sin(35.0 * M_PI / 180);
  EXPECT_NEAR(pose["position"][0].get<double>(), x, 0.05);
  EXPECT_NEAR(pose["position"][1].get<double>(), y, 0.05);
  EXPECT_NEAR(pose["rpy_deg"][2].get<double>(), 35.0, 0.1);
  EXPECT_EQ(pose["association"], json::array({1, 2, 0}));
  const json& c = out["stops"][0]["candidates"][0];
  for (const char* key : {"association", "r_hull", "boxes"}) EXPECT_TRUE(c.contains(key)) << key;
}

// The bundled site: eight beacons, five measurements a stop of which one spurious, outliers 1;
// examples/site8_truth.json holds each stop's true position, heading, matching and spurious.
TEST(LocateCli, TheEightBeaconSiteEndsUniqueWithTheTruthsMatchingSpuriousAndPosition) {
  const std::string dir = std::string(SETLOC_SOURCE_DIR) + "/examples/";
  const auto r = run_setloc("locate --json " + dir + "site8_scene.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  const json truth = json::parse(read_file(dir + "site8_truth.json"));
  ASSERT_EQ(out["status"], "unique") << r.out;
  const int stop = out["pose"]["stop"];
  ASSERT_EQ(out["stops"][stop]["candidates"].size(), 1u);
  const json& c = out["stops"][stop]["candidates"][0];
  const json& t = truth["stops"][stop];
  ASSERT_EQ(c["association"].size(), 8u);
  EXPECT_EQ(c["association"], t["matching"]);
  EXPECT_EQ(c["spurious"], t["spurious"]);
  EXPECT_EQ(out["pose"]["association"], t["matching"]);
  for (int i = 0; i < 3; ++i) {
    const double p = t["position"][i];
    EXPECT_LE(c["position_box"][i][0].get<double>(), p) << i;
    EXPECT_LE(p, c["position_box"][i][1].get<double>()) << i;
  }
  // The sensor is the vehicle: the true heading (yaw) lies in the attitude box too.
  const double heading = t["heading_deg"];
  EXPECT_LE(c["rpy_deg_box"][2][0].get<double>(), heading);
  EXPECT_LE(heading, c["rpy_deg_box"][2][1].get<double>());
}

TEST(LocateCli, ThePoseAndEveryCandidatePoseCarryTheHandOffFields) {
  const auto r = run_setloc("locate " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  const auto check = [](const json& pose) {
    ASSERT_TRUE(pose.contains("covariance")) << pose.dump();
    const json& C = pose["covariance"];
    ASSERT_EQ(C.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(C[i].size(), 6u);
      EXPECT_GT(C[i][i].get<double>(), 0.0);
      for (int k = 0; k < 6; ++k) EXPECT_EQ(C[i][k], C[k][i]);
    }
    // The scene gives bounds only.
    EXPECT_EQ(pose["covariance_from"], "bound/sqrt(3)");
    const json& ros = pose["ros"];
    EXPECT_EQ(ros["frame"], "world");
    EXPECT_EQ(ros["position"], pose["position"]);
    // x, y, z, w beside the contract's w, x, y, z.
    const json& q = pose["quaternion"];
    EXPECT_EQ(ros["orientation_xyzw"], json::array({q[1], q[2], q[3], q[0]}));
    ASSERT_EQ(ros["covariance"].size(), 36u);
    for (int i = 0; i < 36; ++i) EXPECT_EQ(ros["covariance"][i], C[i / 6][i % 6]);
  };
  check(out["pose"]);
  for (const json& stop : out["stops"]) {
    for (const json& c : stop["candidates"]) {
      if (c.contains("pose")) check(c["pose"]);
    }
  }
  // The position's standard deviations lie within the guaranteed box's half-widths.
  const json& box = out["stops"][out["pose"]["stop"].get<int>()]["candidates"][0]["position_box"];
  for (int i = 0; i < 3; ++i) {
    const double half = 0.5 * (box[i][1].get<double>() - box[i][0].get<double>());
    EXPECT_LT(std::sqrt(out["pose"]["covariance"][i][i].get<double>()), half) << i;
  }
}

TEST(LocateCli, AllStopsGoesOnAfterAUniqueCandidate) {
  const auto r = run_setloc("locate --all-stops " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["stops"].size(), example()["stops"].size());
  EXPECT_EQ(out["status"], "unique");
  EXPECT_EQ(out["pose"]["stop"], out["stops"].size() - 1);
}

TEST(LocateCli, BisectAndContractAgreeOnTheCandidates) {
  json one = example();
  one["stops"] = json::array({one["stops"][0]});
  const auto c = locate_json(one, "--method contract");
  const auto b = locate_json(one, "--method bisect --epsilon 0.2");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json jc = json::parse(c.out), jb = json::parse(b.out);
  // Every contract candidate's association appears among bisect's, and bisect
  // evaluates far more boxes.
  for (const auto& cand : jc["stops"][0]["candidates"]) {
    bool found = false;
    for (const auto& other : jb["stops"][0]["candidates"])
      found = found || other["association"] == cand["association"];
    EXPECT_TRUE(found);
  }
  EXPECT_GT(jb["stats"]["boxes_evaluated"].get<double>(),
            10 * jc["stats"]["boxes_evaluated"].get<double>());
}

struct BadCase {
  const char* name;
  std::function<void(json&)> edit;
  const char* message;  // expected in stderr
};

TEST(LocateCli, MalformedScenesExitTwoNamingTheJsonPath) {
  const std::vector<BadCase> cases = {
      {"missing beacons", [](json& j) { j.erase("beacons"); }, "beacons: missing"},
      {"two beacons", [](json& j) { j["beacons"].erase(2); },
       "beacons: expected at least 3 beacons, got 2"},
      {"non-number", [](json& j) { j["beacons"][1][2] = "high"; },
       "beacons[1][2]: expected a number, got a string"},
      {"reversed range",
       [](json& j) {
         j["range"] = json::array({200.0, 1.0});
       },
       "range: must be [min, max] with min < max"},
      {"negative range",
       [](json& j) {
         j["range"] = json::array({-1.0, 10.0});
       },
       "range[0]: must be > 0"},
      {"negative bound", [](json& j) { j["angle_error_arcsec"]["azimuth"] = -5; },
       "angle_error_arcsec.azimuth: must be >= 0 (a bound on |error|)"},
      {"negative sigma",
       [](json& j) {
         j.erase("angle_error_arcsec");
         j["angle_sigma"] = {{"hz", -1.0}, {"v", 1.0}, {"unit", "arcsec"}};
       },
       "angle_sigma.hz: must be >= 0 (a standard deviation)"},
      // Refused also where angle_error_arcsec gives the bounds and it is not used.
      {"bound_sigmas zero", [](json& j) { j["bound_sigmas"] = 0; }, "bound_sigmas: must be > 0"},
      {"a reading key beside a direction",
       [](json& j) {
         j["stops"][0]["measurements"][1]["hz"] = 10.0;
         j["stops"][0]["measurements"][1].erase("azimuth_deg");
       },
       "stops[0].measurements[1]: a reading (hz and v) or a direction (azimuth_deg and "
       "elevation_deg), not keys of both"},
      {"epsilon zero", [](json& j) { j["epsilon"] = 0; }, "epsilon: must be > 0"},
      {"two measurements", [](json& j) { j["stops"][1]["measurements"].erase(0); },
       "stops[1].measurements: expected at least 3 measurements, got 2"},
      {"seventeen measurements",
       [](json& j) {
         for (int i = 0; i < 14; ++i)
           j["stops"][0]["measurements"].push_back(j["stops"][0]["measurements"][0]);
       },
       "stops[0].measurements: expected at most 16 measurements, got 17"},
      {"negative outliers", [](json& j) { j["outliers"] = -1; }, "outliers: must be >= 0"},
      {"fractional outliers", [](json& j) { j["outliers"] = 0.5; },
       "outliers: expected a whole number"},
      {"outliers above M - 3", [](json& j) { j["outliers"] = 1; },
       "outliers: q = 1 but stops[0] has 3 measurements: q must be at most M - 3"},
      // a line of three beacons is no base: more measurements than it holds beacons are needed
      {"a fourth beacon on the line of two",
       [](json& j) {
         j["beacons"].push_back(json::array(
             {2 * j["beacons"][1][0].get<double>() - j["beacons"][0][0].get<double>(),
              2 * j["beacons"][1][1].get<double>() - j["beacons"][0][1].get<double>(),
              2 * j["beacons"][1][2].get<double>() - j["beacons"][0][2].get<double>()}));
       },
       "stops[0].measurements: 3 measurements, of which up to q = 0 spurious, may all be of "
       "beacons 0, 1 and 3, which lie on one line"},
      {"a fourth beacon on the first", [](json& j) { j["beacons"].push_back(j["beacons"][0]); },
       "beacons[3]: beacons 0 and 3 coincide"},
      {"missing azimuth", [](json& j) { j["stops"][2]["measurements"][1].erase("azimuth_deg"); },
       "stops[2].measurements[1].azimuth_deg: missing"},
      {"negative odometry", [](json& j) { j["stops"][1]["odometry"] = -1.0; },
       "stops[1].odometry: must be >= 0"},
      {"missing odometry", [](json& j) { j["stops"][1].erase("odometry"); },
       "stops[1].odometry: missing"},
      {"no stops", [](json& j) { j["stops"] = json::array(); },
       "stops: at least one stop is needed"},
      {"collinear",
       [](json& j) {
         j["beacons"] =
             json::array({json::array({0, 0, 0}), json::array({1, 1, 1}), json::array({3, 3, 3})});
       },
       "beacons: beacons 0, 1 and 2 are collinear"},
      {"duplicate beacons", [](json& j) { j["beacons"][2] = j["beacons"][0]; },
       "beacons[2]: beacons 0 and 2 coincide"},
      {"elevation", [](json& j) { j["stops"][0]["measurements"][0]["elevation_deg"] = 95; },
       "stops[0].measurements[0].elevation_deg: must be within [-90, 90], or beyond it by at most "
       "the elevation bound"},
      {"tracked type", [](json& j) { j["tracked"] = "yes"; }, "tracked: expected true or false"},
      {"an azimuth too large to mean an angle",
       [](json& j) { j["stops"][0]["measurements"][2]["azimuth_deg"] = 1e20; },
       "stops[0].measurements[2].azimuth_deg: magnitude above 1e15"},
      {"a reading too large to mean an angle",
       [](json& j) {
         for (auto& m : j["stops"][0]["measurements"]) {
           m["hz"] = m["azimuth_deg"];
           m["v"] = m["elevation_deg"];
           m.erase("azimuth_deg");
           m.erase("elevation_deg");
         }
         j["stops"][0]["measurements"][1]["hz"] = -1e300;
       },
       "stops[0].measurements[1].hz: magnitude above 1e15"},
      {"a tiny negative bound is written as read", [](json& j) { j["odometry_error"] = -1e-9; },
       "odometry_error: must be >= 0 (a bound on |error|), got -1e-09"},
  };
  for (const auto& c : cases) {
    json j = example();
    c.edit(j);
    const auto r = locate_json(j);
    EXPECT_EQ(r.exit_code, 2) << c.name;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << c.name << ": " << r.err;
  }
}

TEST(LocateCli, SyntaxErrorsNameLineAndColumn) {
  const auto r = run_setloc("locate -", "{\n  \"beacons\": [1, 2,,\n}");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 2, column"), std::string::npos) << r.err;
}

TEST(LocateCli, UnknownKeysAreWarnedAboutButDoNotFail) {
  json j = example();
  j["trackd"] = false;
  const auto r = locate_json(j);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("trackd: unknown key, ignored"), std::string::npos) << r.err;
  // Shown escaped and cut: a key of control characters or a megabyte long is one short line.
  j.erase("trackd");
  j["k\r\x07"
    "ey"] = 1;
  j[std::string(1 << 20, 'x')] = 2;
  const auto odd = locate_json(j);
  EXPECT_EQ(odd.exit_code, 0) << odd.err;
  EXPECT_NE(odd.err.find("k\\r\\x07ey: unknown key, ignored"), std::string::npos) << odd.err;
  EXPECT_NE(odd.err.find(std::string(48, 'x') + "... (1048576 bytes): unknown key, ignored"),
            std::string::npos);
  EXPECT_LT(odd.err.size(), 1000u);
}

// Keys the bounds do not take are said: angle_sigma and bound_sigmas beside angle_error_arcsec.
TEST(LocateCli, SigmaKeysBesideExplicitBoundsAreWarnedAboutAndTheBoundsKept) {
  json j = example();
  const auto plain = locate_json(j);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  j["bound_sigmas"] = 2;
  auto r = locate_json(j);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("bound_sigmas: not used, angle_error_arcsec gives the bounds"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(json::parse(r.out)["angle_bounds"], json::parse(plain.out)["angle_bounds"]);
  j["angle_sigma"] = {{"hz", 1.0}, {"v", 1.0}, {"unit", "arcsec"}};
  r = locate_json(j);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("angle_sigma: ignored, angle_error_arcsec gives the bounds"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(json::parse(r.out)["angle_bounds"], json::parse(plain.out)["angle_bounds"]);
}

TEST(LocateCli, JsonLinesGiveOneResultPerLineInOrderAndFlagBadLines) {
  json a = example(), b = example();
  b["stops"] = json::array({b["stops"][0]});
  json bad = example();
  bad["range"] = json::array({5, 1});
  const std::string input =
      a.dump() + "\n" + b.dump() + "\n" + bad.dump() + "\n" + "\n" + a.dump() + "\n";
  const auto r = run_setloc("locate --jsonl -", input);
  EXPECT_EQ(r.exit_code, 2) << "a bad line makes the run's exit code 2";
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(json::parse(lines[0])["status"], "unique");
  EXPECT_EQ(json::parse(lines[1])["status"], "ambiguous");
  EXPECT_EQ(json::parse(lines[2])["status"], "invalid");
  EXPECT_EQ(json::parse(lines[3])["status"], "invalid");
  EXPECT_EQ(json::parse(lines[4])["status"], "unique");
  EXPECT_NE(r.err.find("line 3: range"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: empty line"), std::string::npos) << r.err;
}

TEST(LocateCli, BlankLinesAtTheEndOfJsonLinesAreNoScenes) {
  const std::string a = example().dump();
  for (const std::string end : {"\n", "\n\n", "\n \n\t\n", "\r\n\r\n"}) {
    const auto r = run_setloc("locate --threads 1 --jsonl -", a + "\n\n" + a + end);
    EXPECT_EQ(r.exit_code, 2) << "the blank line between the scenes is still a bad line";
    const auto lines = lines_of(r.out);
    ASSERT_EQ(lines.size(), 3u) << r.out;
    EXPECT_EQ(json::parse(lines[0])["status"], "unique");
    EXPECT_EQ(json::parse(lines[1])["status"], "invalid");
    EXPECT_EQ(json::parse(lines[2])["status"], "unique");
    EXPECT_EQ(r.err.find("line 4"), std::string::npos) << r.err;
  }
  const auto r = run_setloc("locate --threads 1 --jsonl -", a + "\n\n\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines_of(r.out).size(), 1u);
  EXPECT_EQ(r.err, "");
}

// A batch of no scene writes nothing and exits 0, as an empty list, but is not silent: an empty
// pipe or a wrong file is the usual cause.
TEST(LocateCli, AJsonLinesInputOfNoSceneIsSaid) {
  for (const std::string input : {"", "\n", " \n\t\n", "\r\n"}) {
    const auto r = run_setloc("locate --threads 1 --jsonl -", input);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err,
              "setloc: <stdin>: warning: no scene in the input (empty or blank lines only)\n");
  }
}

TEST(LocateCli, ABoxLimitExitsThreeWithThePartialResult) {
  json j = example();
  const auto r = locate_json(j, "--epsilon 0.0001 --max-boxes 3000");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["status"], "incomplete");
  EXPECT_GE(out["stops"].size(), 1u);
  EXPECT_NE(r.err.find("incomplete"), std::string::npos);
}

// --deadline takes seconds > 0; 1e9 or more, inf among them, is none (the run is not cut).
TEST(LocateCli, AnInfiniteDeadlineIsNoneAndANonPositiveOneIsRefused) {
  const json j = example();
  const auto reference = locate_json(j);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  for (const char* seconds : {"inf", "1e10", "1e300"}) {
    const auto r = locate_json(j, std::string("--deadline ") + seconds);
    EXPECT_EQ(r.exit_code, 0) << seconds << ": " << r.err;
    EXPECT_EQ(json::parse(r.out)["status"], json::parse(reference.out)["status"]) << seconds;
  }
  for (const char* seconds : {"0", "-1", "nan", "soon"}) {
    const auto r = locate_json(j, std::string("--deadline ") + seconds);
    EXPECT_EQ(r.exit_code, 2) << seconds;
    EXPECT_NE(r.err.find(std::string("--deadline: must be a number of seconds > 0 (inf: none), "
                                     "not '") +
                         seconds + "'"),
              std::string::npos)
        << r.err;
  }
}

TEST(LocateCli, EmptyInputAndMissingFilesExitTwo) {
  auto r = run_setloc("locate -", "");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("<stdin>: empty input"), std::string::npos) << r.err;
  r = run_setloc("locate /nonexistent/scene.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/scene.json: cannot open"), std::string::npos) << r.err;
}

TEST(LocateCli, HelpDescribesEveryOption) {
  const auto r = run_setloc("locate --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt :
       {"--epsilon", "--method", "--jsonl", "--all-stops", "--threads", "--max-boxes", "--deadline",
        "--json", "--summary", "--compact", "--output"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
}

}  // namespace
}  // namespace setloc::testing
