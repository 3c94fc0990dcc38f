// What `setloc locate` writes where: the summary for a person (a function of
// the result, tested directly), the JSON piped exactly as the contract fixes,
// --json, --summary, --compact, --output.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/locate.hpp"
#include "cli/locate_summary.hpp"
#include "run_command.hpp"

namespace setloc::testing {
namespace {

using nlohmann::json;
using setloc::cli::LocateCommandOptions;

const std::string kScene = std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_scene.json";

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Candidate candidate(const Association& m, std::size_t boxes) {
  Candidate c;
  c.association = m;
  c.boxes = boxes;
  c.enclosure.position = {Interval(13.9, 14.1), Interval(-18.1, -17.9), Interval(-0.1, 0.1)};
  c.enclosure.rpy_deg = {Interval(-0.5, 0.5), Interval(-0.5, 0.5), Interval(34.5, 35.5)};
  return c;
}

LocateResult two_stops_to_one() {
  LocateResult r;
  r.status = LocateStatus::kUnique;
  r.stops.resize(2);
  r.stops[0].boxes = 1;
  r.stops[0].candidates = {candidate({1, 2, 0}, 1), candidate({0, 1, 2}, 0)};
  r.stops[1].boxes = 2;
  r.stops[1].candidates = {candidate({1, 2, 0}, 2)};
  r.world_T_vehicle = Pose::from_rpy_deg({0.0, 0.0, 35.0}, {14.0, -18.0, 0.0});
  r.stops[1].candidates[0].world_T_vehicle = r.world_T_vehicle;
  r.pose_stop = 1;
  r.pose_candidate = 0;
  return r;
}

TEST(LocateSummary, CountsCandidatesAndBoxesPerStopWithPlurals) {
  const std::string s = cli::locate_summary(two_stops_to_one());
  EXPECT_TRUE(has(s, "stop 0: 2 candidates, 1 box\n")) << s;
  EXPECT_TRUE(has(s, "stop 1: 1 candidate, 2 boxes\n")) << s;
  EXPECT_EQ(cli::count_of(0, "candidate"), "0 candidates");
  EXPECT_EQ(cli::count_of(1, "box", "boxes"), "1 box");
  EXPECT_EQ(cli::count_of(3, "box", "boxes"), "3 boxes");
}

TEST(LocateSummary, GivesStatusPoseWithItsBoxAttitudeAndAssociationInWords) {
  const std::string s = cli::locate_summary(two_stops_to_one());
  EXPECT_TRUE(has(s, "status: unique: one candidate left at stop 1")) << s;
  EXPECT_TRUE(has(s, "  x          14.000 m   [13.900, 14.100]\n")) << s;
  EXPECT_TRUE(has(s, "  z           0.000 m   [-0.100, 0.100]\n")) << s;
  EXPECT_TRUE(has(s, "  roll        0.000 deg [-0.500, 0.500]\n")) << s;
  EXPECT_TRUE(has(s, "  yaw        35.000 deg [34.500, 35.500]\n")) << s;
  EXPECT_TRUE(
      has(s, "measurement 0 is beacon 2, measurement 1 is beacon 0, measurement 2 is beacon 1"))
      << s;
}

TEST(LocateSummary, AnAmbiguousResultListsTheCandidatesLeft) {
  LocateResult r = two_stops_to_one();
  r.status = LocateStatus::kAmbiguous;
  r.world_T_vehicle.reset();
  r.pose_stop = -1;
  r.pose_candidate = -1;
  r.stops.pop_back();
  const std::string s = cli::locate_summary(r);
  EXPECT_TRUE(has(s, "status: ambiguous: 2 candidates left after the last stop (0)")) << s;
  EXPECT_TRUE(has(s, "candidate 1: measurement 0 is beacon 0, measurement 1 is beacon 1")) << s;
  EXPECT_FALSE(has(s, "pose at")) << s;
}

// A many-beacon candidate at stop 1: beacon k is measurement matching[k], or unseen.
LocateResult one_many_beacon_candidate(std::vector<int> matching, std::vector<int> spurious) {
  LocateResult r = two_stops_to_one();
  Candidate& c = r.stops[1].candidates[0];
  c.matching = std::move(matching);
  c.spurious = std::move(spurious);
  c.association = {2, 0, 1};  // of the base triple: not what the summary says
  return r;
}

TEST(LocateSummary, AManyBeaconCandidateIsDescribedByItsMatchingSpuriousAndUnseenBeacons) {
  const std::string s =
      cli::locate_summary(one_many_beacon_candidate({2, -1, -1, 0, -1, 1, 3, -1}, {4}));
  EXPECT_TRUE(
      has(s, "\n  B0 = m2, B3 = m0, B5 = m1, B6 = m3; spurious m4; B1, B2, B4, B7 unseen\n"))
      << s;
  EXPECT_TRUE(has(s, "indices from 0, as in the scene (Bk = mj: beacon k is measurement j); "))
      << s;
  EXPECT_FALSE(has(s, "measurement 0 is")) << s;
  const std::string none = cli::locate_summary(one_many_beacon_candidate({1, 0, -1, 2}, {}));
  EXPECT_TRUE(has(none, "\n  B0 = m1, B1 = m0, B3 = m2; no spurious; B2 unseen\n")) << none;
}

TEST(LocateSummary, ThreeBeaconsAllMatchedReadAsTheAssociation) {
  const std::string s = cli::locate_summary(one_many_beacon_candidate({1, 2, 0}, {}));
  EXPECT_TRUE(
      has(s, "  measurement 0 is beacon 2, measurement 1 is beacon 0, measurement 2 is beacon 1\n"))
      << s;
  EXPECT_FALSE(has(s, "Bk = mj")) << s;
}

TEST(LocateSummary, ThirtyTwoBeaconsCountTheUnseenAndKeepLinesShort) {
  std::vector<int> matching(32, -1);
  for (int j = 0; j < 14; ++j) matching[2 * j + 3] = j;  // 14 beacons matched, 18 unseen
  const std::string s = cli::locate_summary(one_many_beacon_candidate(matching, {14, 15}));
  EXPECT_TRUE(has(s, "B3 = m0, B5 = m1, ")) << s;
  EXPECT_TRUE(has(s, "B29 = m13; spurious m14, m15; 18 beacons unseen\n")) << s;
  for (const std::string& line : lines_of(s)) EXPECT_LE(line.size(), 100u) << line;

  LocateResult ambiguous = one_many_beacon_candidate(matching, {14, 15});
  ambiguous.status = LocateStatus::kAmbiguous;
  ambiguous.world_T_vehicle.reset();
  ambiguous.pose_stop = ambiguous.pose_candidate = -1;
  ambiguous.stops[1].candidates.push_back(ambiguous.stops[1].candidates[0]);
  const std::string a = cli::locate_summary(ambiguous);
  EXPECT_TRUE(has(a, "  candidate 1: B3 = m0, ")) << a;
  for (const std::string& line : lines_of(a)) EXPECT_LE(line.size(), 100u) << line;
}

TEST(LocateSummary, AnEmptyResultSaysNoPoseIsConsistent) {
  LocateResult r;
  r.status = LocateStatus::kEmpty;
  r.stops.resize(1);
  EXPECT_TRUE(has(cli::locate_summary(r), "stop 0: 0 candidates, 0 boxes"));
  EXPECT_TRUE(has(cli::locate_summary(r), "status: empty: no pose is consistent"));
}

TEST(LocateOutput, APersonAtATerminalGetsTheSummaryAndAPipeTheJson) {
  struct Case {
    bool tty, json, summary, jsonl;
    std::string output;
    bool summary_on_stdout, json_on_stdout;
  };
  const Case cases[] = {
      {false, false, false, false, "", false, true},  // piped: the contract's JSON
      {true, false, false, false, "", true, false},   // terminal: the summary
      {true, true, false, false, "", false, true},    // --json on a terminal
      {false, false, true, false, "", true, false},   // --summary piped
      {false, false, false, false, "r.json", false, false},
      {true, false, false, false, "r.json", true, false},
      {true, false, false, true, "", false, true},  // --jsonl: JSON lines, also on a terminal
  };
  for (const Case& c : cases) {
    LocateCommandOptions o;
    o.json = c.json;
    o.summary = c.summary;
    o.jsonl = c.jsonl;
    o.output = c.output;
    const cli::LocateOutput out = cli::choose_output(o, c.tty);
    EXPECT_EQ(out.summary_on_stdout, c.summary_on_stdout)
        << c.tty << c.json << c.summary << c.output;
    EXPECT_EQ(out.json_on_stdout, c.json_on_stdout) << c.tty << c.json << c.summary << c.output;
  }
}

TEST(LocateOutput, PipedOutputIsTheIndentedJsonOfTheContract) {
  const auto r = run_setloc("locate " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(r.out, j.dump(2) + "\n");  // byte for byte what the JSON library writes, indented 2
  EXPECT_EQ(j["status"], "unique");
}

TEST(LocateOutput, SummaryIsPrintedEvenWhenPiped) {
  const auto r = run_setloc("locate --summary " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "stop 0: 6 candidates, ")) << r.out;
  EXPECT_TRUE(has(r.out, "stop 1: 1 candidate, ")) << r.out;
  EXPECT_TRUE(has(r.out, "status: unique")) << r.out;
  EXPECT_TRUE(has(r.out,
                  "measurement 0 is beacon 2, measurement 1 is beacon 0, measurement 2 is "
                  "beacon 1"))
      << r.out;
  EXPECT_FALSE(has(r.out, "{")) << r.out;
}

TEST(LocateOutput, TheSummaryOfTheEightBeaconSiteGivesTheMatchingAndTheBeaconErrorsRange) {
  const auto r = run_setloc("locate --summary " + std::string(SETLOC_SOURCE_DIR) +
                            "/examples/site8_scene.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "status: unique")) << r.out;
  EXPECT_TRUE(has(r.out, "; spurious m")) << r.out;
  EXPECT_TRUE(has(r.out, "(Bk = mj: beacon k is measurement j)")) << r.out;
  EXPECT_FALSE(has(r.out, "measurement 0 is")) << r.out;

  json scene =
      json::parse(read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/site8_scene.json"));
  scene["beacon_error"] = 0.002;
  const auto same = run_setloc("locate --summary -", scene.dump());
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_TRUE(has(same.out, "beacon error 0.002 m (each of the 8 beacons)\n")) << same.out;
  scene["beacon_error"] = {0.002, 0.001, 0.002, 0.002, 0.003, 0.002, 0.002, 0.002};
  const auto spread = run_setloc("locate --summary -", scene.dump());
  ASSERT_EQ(spread.exit_code, 0) << spread.err;
  EXPECT_TRUE(has(spread.out, "beacon error 0.001 to 0.003 m (8 beacons)\n")) << spread.out;
}

TEST(LocateOutput, CompactJsonIsOneLineWithTheSameResult) {
  const auto indented = run_setloc("locate " + kScene);
  const auto compact = run_setloc("locate --json --compact " + kScene);
  ASSERT_EQ(compact.exit_code, 0) << compact.err;
  ASSERT_EQ(lines_of(compact.out).size(), 1u);
  json a = json::parse(indented.out), b = json::parse(compact.out);
  EXPECT_EQ(compact.out, b.dump() + "\n");
  a.erase("stats");  // times differ from run to run
  b.erase("stats");
  EXPECT_EQ(a, b);
}

TEST(LocateOutput, OutputFileGetsTheJsonAndStandardOutputTheSummaryOrNothing) {
  const std::string file = scratch_path("result.json");
  const auto quiet = run_setloc("locate --output " + file + " " + kScene);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.out, "");
  const std::string text = read_file(file);
  EXPECT_EQ(text, json::parse(text).dump(2) + "\n");
  EXPECT_EQ(json::parse(text)["status"], "unique");

  const auto both = run_setloc("locate --summary --compact --output " + file + " " + kScene);
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_TRUE(has(both.out, "status: unique")) << both.out;
  EXPECT_EQ(lines_of(read_file(file)).size(), 1u);
}

TEST(LocateOutput, JsonLinesGoToTheOutputFileOneLinePerScene) {
  const std::string file = scratch_path("results.jsonl");
  const std::string scene = json::parse(read_file(kScene)).dump();
  const auto r = run_setloc("locate --jsonl --output " + file + " -", scene + "\n" + scene + "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const auto lines = lines_of(read_file(file));
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& l : lines) EXPECT_EQ(json::parse(l)["status"], "unique");
}

TEST(LocateOutput, UnusableOutputOptionsExitTwo) {
  const auto unwritable = run_setloc("locate --output /nonexistent-dir/r.json " + kScene);
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_TRUE(has(unwritable.err, "--output: cannot write /nonexistent-dir/r.json"))
      << unwritable.err;
  EXPECT_EQ(run_setloc("locate --json --summary " + kScene).exit_code, 2);
  EXPECT_EQ(run_setloc("locate --jsonl --summary -").exit_code, 2);
}

}  // namespace
}  // namespace setloc::testing
